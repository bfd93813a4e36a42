; The SGPlan domain of sgkit: a robot rearranging one AI2-THOR room (thesis 3.1.1-3.1.2).
;
; Written for sgkit from the action table of the thesis (Table 4): look, examine-receptacle,
; go-to-location, open/close, pickup, put, clean (sink), heat (microwave), cool (fridge),
; toggle and slice, with Table 4's costs. Two actions are added for Table 3's "stack and
; place" task: stack-object puts an item into a receptacle object (an apple into a bowl) and
; unstack-object takes it out again.
;
; Vocabulary. An `item` is a thing the robot handles (an apple, a bowl, a desk lamp); the
; name `object` is taken, it is PDDL's root type. A `receptacle` is furniture fixed in the
; room (a fridge, a drawer, a countertop); the robot stands at the `location` in front of
; it. Every AI2-THOR class is a PDDL type (Apple - item, Fridge - receptacle), so a goal can
; say "some apple in some fridge" with typed quantifiers. A type cannot be an argument,
; though, so each class is also a constant (AppleType - otype, FridgeType - rtype): that is
; what lets one static table, canContain, say which class fits into which.
;
; Support is a tree, as in the scene graph: an item is directly in a receptacle
; (inReceptacle), directly in an item (inObject), or stands at a location (a floor lamp).
; objectAtLocation holds for what stands at a location or directly in a receptacle there;
; an item inside a bowl travels with the bowl.

(define (domain sgplan)
  (:requirements :typing :negative-preconditions :disjunctive-preconditions :equality
                 :existential-preconditions :conditional-effects :action-costs)

  (:types
    agent location item receptacle otype rtype - object
    AlarmClock Apple BaseballBat BasketBall Book Bowl Box Bread ButterKnife CD Candle
    CellPhone Cloth CreditCard Cup DeskLamp DishSponge Egg FloorLamp Fork Glassbottle
    HandTowel Kettle KeyChain Knife Ladle Laptop Lettuce Mug Newspaper Pan PaperTowel Pen
    Pencil PepperShaker Pillow Plate Plunger Pot Potato RemoteControl SaltShaker SoapBar
    SoapBottle Spatula Spoon SprayBottle Statue TennisRacket TissueBox ToiletPaper
    ToiletPaperRoll Tomato Towel Vase Watch WateringCan WineBottle - item
    ArmChair BathtubBasin Bed Cabinet Cart CoffeeMachine CoffeeTable CounterTop Desk
    DiningTable Drawer Dresser Fridge GarbageCan HandTowelHolder LaundryHamper Microwave
    Ottoman Safe Shelf SideTable SinkBasin Sofa StoveBurner TVStand Toaster Toilet
    ToiletPaperHanger TowelHolder - receptacle)

  (:constants
    AlarmClockType AppleType BaseballBatType BasketBallType BookType BowlType BoxType
    BreadType ButterKnifeType CDType CandleType CellPhoneType ClothType CreditCardType
    CupType DeskLampType DishSpongeType EggType FloorLampType ForkType GlassbottleType
    HandTowelType KettleType KeyChainType KnifeType LadleType LaptopType LettuceType MugType
    NewspaperType PanType PaperTowelType PenType PencilType PepperShakerType PillowType
    PlateType PlungerType PotType PotatoType RemoteControlType SaltShakerType SoapBarType
    SoapBottleType SpatulaType SpoonType SprayBottleType StatueType TennisRacketType
    TissueBoxType ToiletPaperType ToiletPaperRollType TomatoType TowelType VaseType
    WatchType WateringCanType WineBottleType - otype
    ArmChairType BathtubBasinType BedType CabinetType CartType CoffeeMachineType
    CoffeeTableType CounterTopType DeskType DiningTableType DrawerType DresserType
    FridgeType GarbageCanType HandTowelHolderType LaundryHamperType MicrowaveType
    OttomanType SafeType ShelfType SideTableType SinkBasinType SofaType StoveBurnerType
    TVStandType ToasterType ToiletType ToiletPaperHangerType TowelHolderType - rtype)

  (:predicates
    ; where things are
    (atLocation ?a - agent ?l - location)
    (receptacleAtLocation ?r - receptacle ?l - location)      ; static
    (objectAtLocation ?o - item ?l - location)
    (inReceptacle ?o - item ?r - receptacle)
    (inObject ?o - item ?c - item)
    (holds ?a - agent ?o - item)
    (holdsAny ?a - agent)
    ; classes and what fits where (all static)
    (receptacleType ?r - receptacle ?t - rtype)
    (objectType ?o - item ?t - otype)
    (canContain ?rt - rtype ?ot - otype)
    (canStack ?ct - otype ?ot - otype)                         ; a ct item can hold an ot
    ; affordances (static) and the states they lead to
    (openable ?r - receptacle) (opened ?r - receptacle)
    (pickupable ?o - item)
    (cleanable ?o - item) (isClean ?o - item)
    (heatable ?o - item) (isHot ?o - item)
    (coolable ?o - item) (isCool ?o - item)
    (toggleable ?o - item) (isOn ?o - item) (isToggled ?o - item)
    (sliceable ?o - item) (isSliced ?o - item)
    ; what the robot has looked at
    (checked ?r - receptacle)
    (examined ?l - location))

  (:functions (total-cost) - number)

  (:action look
    :parameters (?a - agent ?l - location)
    :precondition (atLocation ?a ?l)
    :effect (and (examined ?l) (increase (total-cost) 0)))

  (:action examine-receptacle
    :parameters (?a - agent ?r - receptacle)
    :precondition (exists (?l - location)
                    (and (atLocation ?a ?l) (receptacleAtLocation ?r ?l)))
    :effect (and (checked ?r) (increase (total-cost) 0)))

  ; Go to the location of receptacle ?r. Table 4 allows going where one already is; the
  ; inequality drops those useless self-loops.
  (:action go-to-location
    :parameters (?a - agent ?s - location ?e - location ?r - receptacle)
    :precondition (and (atLocation ?a ?s) (receptacleAtLocation ?r ?e) (not (= ?s ?e)))
    :effect (and (not (atLocation ?a ?s)) (atLocation ?a ?e) (increase (total-cost) 1)))

  (:action open-object
    :parameters (?a - agent ?l - location ?r - receptacle)
    :precondition (and (openable ?r) (not (opened ?r))
                       (atLocation ?a ?l) (receptacleAtLocation ?r ?l))
    :effect (and (opened ?r) (checked ?r) (increase (total-cost) 1)))

  (:action close-object
    :parameters (?a - agent ?l - location ?r - receptacle)
    :precondition (and (openable ?r) (opened ?r)
                       (atLocation ?a ?l) (receptacleAtLocation ?r ?l))
    :effect (and (not (opened ?r)) (increase (total-cost) 1)))

  ; One hand: pick up only with an empty hand, and only from an open (or unopenable)
  ; receptacle. A bowl is lifted with whatever is in it.
  (:action pickup-object
    :parameters (?a - agent ?l - location ?o - item ?r - receptacle)
    :precondition (and (pickupable ?o) (atLocation ?a ?l) (receptacleAtLocation ?r ?l)
                       (inReceptacle ?o ?r) (not (holdsAny ?a))
                       (or (not (openable ?r)) (opened ?r)))
    :effect (and (not (inReceptacle ?o ?r)) (holds ?a ?o) (holdsAny ?a)
                 (not (objectAtLocation ?o ?l)) (increase (total-cost) 1)))

  (:action put-object
    :parameters (?a - agent ?l - location ?o - item ?r - receptacle ?ot - otype ?rt - rtype)
    :precondition (and (holds ?a ?o) (objectType ?o ?ot) (canContain ?rt ?ot)
                       (receptacleType ?r ?rt) (receptacleAtLocation ?r ?l) (atLocation ?a ?l)
                       (or (not (openable ?r)) (opened ?r)))
    :effect (and (inReceptacle ?o ?r) (not (holds ?a ?o)) (not (holdsAny ?a))
                 (objectAtLocation ?o ?l) (increase (total-cost) 1)))

  ; Put the held item ?o into the receptacle object ?c (a bowl, a mug) that stands in ?r.
  (:action stack-object
    :parameters (?a - agent ?l - location ?o - item ?c - item ?r - receptacle
                 ?ot - otype ?ct - otype)
    :precondition (and (objectType ?o ?ot) (objectType ?c ?ct) (canStack ?ct ?ot)
                       (atLocation ?a ?l) (receptacleAtLocation ?r ?l) (inReceptacle ?c ?r)
                       (holds ?a ?o) (or (not (openable ?r)) (opened ?r)))
    :effect (and (inObject ?o ?c) (not (holds ?a ?o)) (not (holdsAny ?a))
                 (increase (total-cost) 1)))

  (:action unstack-object
    :parameters (?a - agent ?l - location ?o - item ?c - item ?r - receptacle)
    :precondition (and (pickupable ?o) (atLocation ?a ?l) (receptacleAtLocation ?r ?l)
                       (inReceptacle ?c ?r) (inObject ?o ?c) (not (holdsAny ?a))
                       (or (not (openable ?r)) (opened ?r)))
    :effect (and (not (inObject ?o ?c)) (holds ?a ?o) (holdsAny ?a)
                 (increase (total-cost) 1)))

  (:action clean-object
    :parameters (?a - agent ?l - location ?o - item ?r - receptacle)
    :precondition (and (cleanable ?o) (holds ?a ?o) (atLocation ?a ?l)
                       (receptacleAtLocation ?r ?l) (receptacleType ?r SinkBasinType))
    :effect (and (isClean ?o) (increase (total-cost) 5)))

  (:action heat-object
    :parameters (?a - agent ?l - location ?o - item ?r - receptacle)
    :precondition (and (heatable ?o) (holds ?a ?o) (atLocation ?a ?l)
                       (receptacleAtLocation ?r ?l) (receptacleType ?r MicrowaveType))
    :effect (and (not (isCool ?o)) (isHot ?o) (increase (total-cost) 5)))

  (:action cool-object
    :parameters (?a - agent ?l - location ?o - item ?r - receptacle)
    :precondition (and (coolable ?o) (holds ?a ?o) (atLocation ?a ?l)
                       (receptacleAtLocation ?r ?l) (receptacleType ?r FridgeType))
    :effect (and (isCool ?o) (not (isHot ?o)) (increase (total-cost) 5)))

  ; Switch a light source on or off: one action, two conditional effects. Table 4 reaches
  ; the light through the receptacle it stands in; here it is reached where it stands,
  ; which also covers floor lamps, which stand in no receptacle.
  (:action toggle-object
    :parameters (?a - agent ?l - location ?o - item)
    :precondition (and (toggleable ?o) (atLocation ?a ?l) (objectAtLocation ?o ?l))
    :effect (and (when (isOn ?o) (not (isOn ?o)))
                 (when (not (isOn ?o)) (isOn ?o))
                 (isToggled ?o) (increase (total-cost) 5)))

  (:action slice-object
    :parameters (?a - agent ?l - location ?co - item ?ko - item)
    :precondition (and (sliceable ?co) (objectAtLocation ?co ?l) (atLocation ?a ?l)
                       (holds ?a ?ko)
                       (or (objectType ?ko KnifeType) (objectType ?ko ButterKnifeType)))
    :effect (and (isSliced ?co) (increase (total-cost) 5))))
