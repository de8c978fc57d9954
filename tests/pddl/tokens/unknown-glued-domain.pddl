(define (domain unknown-glued)
  (:requirements :strips)
  (:predicates (on ?x))
  (:action touch
    :parameters (?x)
    :precondition (holding?x)
    :effect (on ?x)))
