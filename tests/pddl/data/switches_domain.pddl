; 2^n states of n independent switches and a goal no state reaches: turning p on turns q off
; and back. The relaxation reaches the goal, so only search finds out, and it holds every
; state it meets: the memory-limit test's load (tests/pddl/cli_limits_test.cc).
(define (domain switches)
  (:requirements :strips)
  (:predicates (switch ?s) (on ?s) (p) (q))
  (:action turn-on
    :parameters (?s)
    :precondition (switch ?s)
    :effect (on ?s))
  (:action turn-off
    :parameters (?s)
    :precondition (and (switch ?s) (on ?s))
    :effect (not (on ?s)))
  (:action make-p
    :effect (and (p) (not (q))))
  (:action make-q
    :effect (and (q) (not (p)))))
