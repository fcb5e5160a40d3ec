; Clauses and negative literals in :init: at least one of (live a), (live b); not both.
(define (problem trap-clauses)
  (:domain trap)
  (:objects a b c - lever)
  (:init (or (live a) (live b)) (or (not (live a)) (not (live b))) (unknown (live c)))
  (:goal (done)))
