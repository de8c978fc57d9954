(define (domain broken)
  (:predicates (clear ?x))
  (:action touch
    :parameters (?x)
    :precondition (and (clear ?x) (holding ?x))
    :effect (not (clear ?x))))
