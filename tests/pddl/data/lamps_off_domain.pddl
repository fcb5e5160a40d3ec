; lamps_domain.pddl with a step that turns a lit lamp off: its goals are not lasting.
(define (domain lamps)
  (:requirements :strips :typing)
  (:types lamp)
  (:predicates (lit ?l - lamp) (wired ?l - lamp))
  (:action test-wire
    :parameters (?l - lamp)
    :observe (wired ?l))
  (:action switch-on
    :parameters (?l - lamp)
    :precondition (wired ?l)
    :effect (lit ?l))
  (:action switch-off
    :parameters (?l - lamp)
    :effect (not (lit ?l)))
  (:action rewire
    :parameters (?l - lamp)
    :effect (wired ?l)))
