(define (domain broken)
  (:requirements :typing)
  (:types block)
  (:predicates (clear ?x - block))
  (:action touch
    :parameters (?x - blok)
    :precondition (clear ?x)
    :effect (not (clear ?x))))
