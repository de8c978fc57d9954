; action costs from a static cost function: the cheapest route is not the shortest one
(define (domain roads)
  (:requirements :strips :typing :action-costs)
  (:types city)
  (:predicates (at ?c - city) (road ?a - city ?b - city))
  (:functions (total-cost) - number (road-length ?a - city ?b - city) - number)
  (:action drive
    :parameters (?a - city ?b - city)
    :precondition (and (at ?a) (road ?a ?b))
    :effect (and (not (at ?a)) (at ?b) (increase (total-cost) (road-length ?a ?b)))))

;;;; problem
(define (problem roads-1)
  (:domain roads)
  (:objects a b c d - city)
  (:init (at a)
         (road a d) (= (road-length a d) 10)
         (road a b) (= (road-length a b) 2)
         (road b c) (= (road-length b c) 2)
         (road c d) (= (road-length c d) 3))
  (:goal (at d))
  (:metric minimize (total-cost)))
