; The house domain of sgkit: a robot moving objects about a building of several rooms.
;
; Written for sgkit after the thesis's future work (a scene graph planning benchmark at the
; scale of buildings) and in the spirit of Taskography's Rearrangement and Courier domains
; (Agia et al. 2022). The state follows the layers of a 3D scene graph (thesis 2.2): a
; building holds rooms, a room holds places (where the robot can stand), a place reaches
; receptacles (a fridge, a desk), and receptacles hold items (an apple, a book).
;
; Moving is hierarchical. Inside a room the robot goes from place to place directly; to
; change rooms it must go to a door place and cross the door to the door place on the other
; side. So a plan that fetches something from another room has to pass every door between
; the two rooms, which is what makes the rooms of a scene graph matter to a planner.
;
; Carrying uses a bag of slots: the problem declares one `slot` object per slot, and
; picking an item up puts it into a free slot. Rearrangement(k) is a problem with a bag of
; one slot (a hand); Courier(n, k) has n slots. A counter (count0 ... countN chained by a
; successor table) would avoid telling apart the ways of filling the slots, but it misleads
; the delete relaxation behind h_FF: "the bag holds one item", which putting down needs,
; is then reached most cheaply by picking up whatever lies nearest, and the relaxed plans
; fill with such junk. With slots, only picking up the item itself lets one put it down.
;
; Item and receptacle classes are objects (appletype - otype, fridgetype - rtype), as in the
; SGPlan domain, so that one static table, can-hold, says which class fits into which.

(define (domain house)
  (:requirements :typing :negative-preconditions :equality)

  (:types agent room place receptacle item slot otype rtype - object)

  (:predicates
    ; the building (all static)
    (place-in ?p - place ?r - room)                 ; the place lies in the room
    (receptacle-at ?c - receptacle ?p - place)      ; the receptacle is reached from the place
    (door ?p - place ?q - place)                    ; a door leads from place ?p to place ?q
    ; the robot
    (agent-in ?a - agent ?r - room)
    (agent-at ?a - agent ?p - place)
    (free ?s - slot)                                ; the slot of the bag is empty
    (in-slot ?i - item ?s - slot)                   ; the item is carried in the slot
    ; the items
    (in ?i - item ?c - receptacle)
    ; classes and what fits where (all static)
    (item-type ?i - item ?t - otype)
    (receptacle-type ?c - receptacle ?t - rtype)
    (can-hold ?rt - rtype ?ot - otype))

  ; Walk to another place of the room the robot is in.
  (:action go-to-place
    :parameters (?a - agent ?r - room ?from - place ?to - place)
    :precondition (and (agent-in ?a ?r) (agent-at ?a ?from) (place-in ?from ?r)
                       (place-in ?to ?r) (not (= ?from ?to)))
    :effect (and (not (agent-at ?a ?from)) (agent-at ?a ?to)))

  ; Go through the door at place ?from into the room of place ?to.
  (:action cross-door
    :parameters (?a - agent ?from - place ?to - place ?r1 - room ?r2 - room)
    :precondition (and (agent-at ?a ?from) (door ?from ?to) (agent-in ?a ?r1)
                       (place-in ?from ?r1) (place-in ?to ?r2))
    :effect (and (not (agent-at ?a ?from)) (agent-at ?a ?to)
                 (not (agent-in ?a ?r1)) (agent-in ?a ?r2)))

  ; Take item ?i out of receptacle ?c into a free slot of the bag.
  (:action pick
    :parameters (?a - agent ?i - item ?c - receptacle ?p - place ?s - slot)
    :precondition (and (agent-at ?a ?p) (receptacle-at ?c ?p) (in ?i ?c) (free ?s))
    :effect (and (not (in ?i ?c)) (not (free ?s)) (in-slot ?i ?s)))

  ; Put a carried item into a receptacle whose class can hold the item's class. (Not named
  ; `place`: that is a type, and unified-planning refuses a type and an action of one name.)
  (:action put
    :parameters (?a - agent ?i - item ?c - receptacle ?p - place ?s - slot
                 ?ot - otype ?rt - rtype)
    :precondition (and (agent-at ?a ?p) (receptacle-at ?c ?p) (in-slot ?i ?s)
                       (item-type ?i ?ot) (receptacle-type ?c ?rt) (can-hold ?rt ?ot))
    :effect (and (in ?i ?c) (not (in-slot ?i ?s)) (free ?s))))
