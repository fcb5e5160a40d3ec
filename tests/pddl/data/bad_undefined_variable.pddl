(define (domain bad)
  (:predicates (p ?x))
  (:action a
    :parameters (?x)
    :effect (p ?y)))
