; names glued to variables, as a published ipc airport domain writes them: "(aircraft?a)" is the
; predicate aircraft of the variable ?a, ":parameters(?a?from" two variables after a keyword
(define (domain glued)
  (:requirements :strips)
  (:predicates (aircraft ?a) (place ?p) (at ?a ?p) (moved ?a))
  (:action move
    :parameters(?a?from ?to)
    :precondition (and (aircraft?a) (place?from) (place ?to) (at?a?from))
    :effect (and (at ?a?to) (not (at?a ?from)) (moved?a))))
