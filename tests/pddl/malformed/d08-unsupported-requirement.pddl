(define (domain broken)
  (:requirements :strips :durative-actions)
  (:predicates (clear ?x)))
