(define (domain broken)
  (:requirements :action-costs)
  (:predicates (clear ?x))
  (:functions (total-cost) - number (fuel) - number)
  (:action touch
    :parameters (?x)
    :effect (and (not (clear ?x)) (increase (fuel) 2))))
