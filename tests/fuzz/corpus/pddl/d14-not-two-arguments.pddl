(define (domain broken)
  (:predicates (clear ?x))
  (:action touch
    :parameters (?x ?y)
    :precondition (not (clear ?x) (clear ?y))
    :effect (not (clear ?x))))
