(define (domain broken)
  (:predicates (on ?x ?y) (clear ?x))
  (:action touch
    :parameters (?x)
    :precondition (on ?x)
    :effect (not (clear ?x))))
