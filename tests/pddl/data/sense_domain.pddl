; A robot in a corridor: the door to the right is open or closed; it can sense the door.
(define (domain corridor)
  (:requirements :strips :typing)
  (:types room)
  (:predicates (at ?r - room) (door-open) (adj ?a ?b - room) (lit ?r - room))
  (:action sense-door
    :parameters (?r - room)
    :precondition (at ?r)
    :observe (door-open))
  (:action go-through
    :parameters (?a - room ?b - room)
    :precondition (and (at ?a) (adj ?a ?b) (door-open))
    :effect (and (not (at ?a)) (at ?b)))
  (:action go-around
    :parameters (?a - room ?b - room)
    :precondition (and (at ?a) (adj ?a ?b) (not (door-open)))
    :effect (and (not (at ?a)) (at ?b)))
  (:action switch-on
    :parameters (?r - room)
    :precondition (at ?r)
    :effect (when (door-open) (lit ?r))))
