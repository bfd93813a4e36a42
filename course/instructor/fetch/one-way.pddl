; A one-way door: the robot may enter the garden but not come back the same way.
(define (problem one-way) (:domain fetch)
  (:objects hall garden shed - room ball - item)
  (:init (robot-at hall) (hand-empty) (at ball garden)
         (door hall garden) (door garden shed) (door shed hall))
  (:goal (and (at ball hall) (robot-at garden))))
