(define (domain bad)
  (:predicates (p ?x) (q))
  (:action a
    :parameters (?x)
    :precondition (and (q) (p ?x ?x))
    :effect (q)))
