(define (domain comment-glued);the name ends at the ';'
  (:requirements :strips)
  (:predicates (on ?x);a comment right after ')'
               (off?x;and one right after a variable: the ')' is on the next line
               ))
  (:action flip;after the action name
    :parameters (?x)
    :precondition (on ?x)
    :effect (and (off ?x) (not (on ?x)))))
