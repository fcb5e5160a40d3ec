; Lamps that stay lit once switched on (lasting goals), and a switch that can turn one off
; again (lamps_off_problem.pddl's domain variant): tests/pddl/lasting_goals_test.cc.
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
  (:action rewire
    :parameters (?l - lamp)
    :effect (wired ?l)))
