; Two items to swap rooms through a corridor: the one hand makes the robot go twice.
(define (problem two-items) (:domain fetch)
  (:objects kitchen hall office - room mug book - item)
  (:init (robot-at hall) (hand-empty) (at mug kitchen) (at book office)
         (door kitchen hall) (door hall kitchen) (door hall office) (door office hall))
  (:goal (and (at mug office) (at book kitchen))))
