(define (domain broken)
  (:predicates (on ?x ?y))
  (:action touch
    :parameters (?x)
    :precondition (on ?x ?y)
    :effect (not (on ?x ?x))))
