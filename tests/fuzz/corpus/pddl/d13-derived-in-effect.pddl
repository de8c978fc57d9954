(define (domain broken)
  (:requirements :derived-predicates)
  (:predicates (clear ?x) (safe ?x))
  (:derived (safe ?x) (clear ?x))
  (:action touch
    :parameters (?x)
    :effect (and (not (clear ?x)) (safe ?x))))
