(define (domain base)
  (:predicates (clear ?x)))
