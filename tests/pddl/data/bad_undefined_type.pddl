(define (domain bad)
  (:types block)
  (:predicates (p ?x - blok))
)
