(define (problem clinic-3)
  (:domain clinic)
  (:init (oneof (ill i1) (ill i2) (ill i3)))
  (:goal (cured)))
