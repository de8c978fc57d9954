(define (domain broken)
  (:predicates (clear ?x))
  (:axioms (clear ?x)))
