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
