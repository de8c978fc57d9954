(define (domain broken)
  (:predicates (clear ?x))
  (:action touch
    :parameters (x)
    :effect (not (clear ?x))))
