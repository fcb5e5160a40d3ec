; Wumpus-like caves (after the suite's wumpus): a cell is safe unless it has a pit or a wumpus,
; stated by general clauses in :init; smelling and feeling at a cell tell about its neighbour.
(define (domain caves)
  (:types cell)
  (:predicates (at ?c - cell) (adj ?a ?b - cell) (safe ?c - cell) (pit ?c - cell)
               (wumpus ?c - cell) (stench ?c - cell) (breeze ?c - cell))
  (:action move
    :parameters (?a - cell ?b - cell)
    :precondition (and (at ?a) (adj ?a ?b) (safe ?b))
    :effect (and (not (at ?a)) (at ?b)))
  (:action smell
    :parameters (?c - cell)
    :precondition (at ?c)
    :observe (stench ?c))
  (:action feel
    :parameters (?c - cell)
    :precondition (at ?c)
    :observe (breeze ?c)))
