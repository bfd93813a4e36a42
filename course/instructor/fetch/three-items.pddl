; Three items gathered in one room, already holding one of them.
(define (problem three-items) (:domain fetch)
  (:objects a b c - room cup pen box - item)
  (:init (robot-at a) (holding cup) (at pen b) (at box c)
         (door a b) (door b a) (door b c) (door c b))
  (:goal (and (at cup c) (at pen c) (at box c) (robot-at a))))
