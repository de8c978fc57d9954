(define (domain broken)
  (:requirements :strips :teleportation)
  (:predicates (clear ?x)))
