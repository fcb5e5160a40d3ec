; After the suite's medpks: a stain test makes the dye match the illness; inspecting a dye
; tells whether it shows; a cure needs the illness known.
(define (domain clinic)
  (:types illness dye)
  (:constants i1 i2 i3 - illness s1 s2 s3 - dye)
  (:predicates (ill ?i - illness) (stain ?s - dye) (cured))
  (:action do-stain
    :effect (and (when (ill i1) (stain s1)) (when (ill i2) (stain s2)) (when (ill i3) (stain s3))))
  (:action inspect
    :parameters (?s - dye)
    :observe (stain ?s))
  (:action treat
    :parameters (?i - illness)
    :precondition (ill ?i)
    :effect (cured)))
