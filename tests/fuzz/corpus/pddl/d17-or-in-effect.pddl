(define (domain broken)
  (:predicates (clear ?x) (on ?x ?y))
  (:action touch
    :parameters (?x)
    :effect (or (clear ?x) (not (clear ?x)))))
