; An unsolvable instance: one of two levers is live, nothing can tell which, and pulling the
; dead lever jams the machine for good.
(define (domain trap)
  (:types lever)
  (:predicates (live ?l - lever) (done) (jammed))
  (:action pull
    :parameters (?l - lever)
    :precondition (not (jammed))
    :effect (and (when (live ?l) (done)) (when (not (live ?l)) (jammed)))))
