; a small valid domain; the malformed problems below are written against it
(define (domain base)
  (:requirements :strips :typing :negative-preconditions :action-costs)
  (:types block hand - object)
  (:constants table - block)
  (:predicates (on ?x - block ?y - block) (clear ?x - block)
               (holding ?h - hand ?x - block) (free ?h - hand))
  (:functions (total-cost) - number)
  (:action pick
    :parameters (?h - hand ?x - block ?y - block)
    :precondition (and (free ?h) (clear ?x) (on ?x ?y))
    :effect (and (holding ?h ?x) (clear ?y) (not (on ?x ?y)) (not (free ?h))
                 (increase (total-cost) 1))))

;;;; problem
(define (problem base-1)
  (:domain base)
  (:objects a b - block h - hand)
  (:init (on a b) (on b table) (clear a) (free h))
  (:goal (holding h a))
  (:metric minimize (total-cost)))
