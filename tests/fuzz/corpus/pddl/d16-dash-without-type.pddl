(define (domain broken)
  (:requirements :typing)
  (:types block -)
  (:predicates (clear ?x)))
