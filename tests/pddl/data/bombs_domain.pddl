; Bombs in packages (after the suite's ebtcs): exactly one package holds the bomb.
(define (domain bombs)
  (:types package bomb toilet)
  (:predicates (in ?p - package ?b - bomb) (defused ?b - bomb) (nclog ?t - toilet))
  (:action sense
    :parameters (?p - package ?b - bomb)
    :observe (in ?p ?b))
  (:action dunk
    :parameters (?p - package ?b - bomb ?t - toilet)
    :precondition (and (nclog ?t) (in ?p ?b))
    :effect (and (defused ?b) (not (nclog ?t))))
  (:action flush
    :parameters (?t - toilet)
    :effect (nclog ?t)))
