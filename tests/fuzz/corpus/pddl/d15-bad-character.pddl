(define (domain broken)
  (:predicates (clear ?x) (café ?x)))
