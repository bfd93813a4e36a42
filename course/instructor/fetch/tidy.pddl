; Clear the desk: the pen must leave the study, and the robot end in the hall.
(define (problem tidy) (:domain fetch)
  (:objects hall study - room pen - item)
  (:init (robot-at hall) (hand-empty) (at pen study) (door hall study) (door study hall))
  (:goal (and (not (at pen study)) (robot-at hall))))
