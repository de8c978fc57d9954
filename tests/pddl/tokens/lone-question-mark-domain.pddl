(define (domain lone-question-mark)
  (:requirements :strips)
  (:predicates (on ?x ?y))
  (:action touch
    :parameters (?x ??y)
    :precondition (on ?x ?y)
    :effect (on ?y ?x)))
