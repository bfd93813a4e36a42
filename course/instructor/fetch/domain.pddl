; The rules of assignment 4, as the instructor's reference model.
(define (domain fetch)
  (:requirements :strips :typing)
  (:types room item)
  (:predicates (robot-at ?r - room) (at ?i - item ?r - room) (holding ?i - item)
               (hand-empty) (door ?from - room ?to - room))
  (:action move
    :parameters (?from - room ?to - room)
    :precondition (and (robot-at ?from) (door ?from ?to))
    :effect (and (robot-at ?to) (not (robot-at ?from))))
  (:action pick
    :parameters (?i - item ?r - room)
    :precondition (and (robot-at ?r) (at ?i ?r) (hand-empty))
    :effect (and (holding ?i) (not (at ?i ?r)) (not (hand-empty))))
  (:action place
    :parameters (?i - item ?r - room)
    :precondition (and (robot-at ?r) (holding ?i))
    :effect (and (at ?i ?r) (hand-empty) (not (holding ?i)))))
