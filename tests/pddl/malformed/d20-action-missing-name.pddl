(define (domain broken)
  (:predicates (clear ?x))
  (:action :parameters (?x) :effect (not (clear ?x))))
