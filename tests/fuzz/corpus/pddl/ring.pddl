; recursive derived predicate through a cycle: power flows around a ring from any source.
; negating a cyclic derived fact exactly in the heuristic would wrongly call the goal unreachable.
(define (domain powered-ring)
  (:requirements :strips :derived-predicates :negative-preconditions :existential-preconditions)
  (:predicates (link ?x ?y) (source ?x) (powered ?x))
  (:derived (powered ?x) (or (source ?x) (exists (?y) (and (link ?y ?x) (powered ?y)))))
  (:action cut :parameters (?x) :precondition (source ?x) :effect (not (source ?x))))

;;;; problem
(define (problem ring-1)
  (:domain powered-ring)
  (:objects a b c)
  (:init (source b) (link a b) (link b c) (link c a))
  (:goal (not (powered a))))
