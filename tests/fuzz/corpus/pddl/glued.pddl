; names glued to variables, as a published ipc airport domain writes them: "(aircraft?a)" is the
; predicate aircraft of the variable ?a, ":parameters(?a?from" two variables after a keyword
(define (domain glued)
  (:requirements :strips)
  (:predicates (aircraft ?a) (place ?p) (at ?a ?p) (moved ?a))
  (:action move
    :parameters(?a?from ?to)
    :precondition (and (aircraft?a) (place?from) (place ?to) (at?a?from))
    :effect (and (at ?a?to) (not (at?a ?from)) (moved?a))))

;;;; problem
; the glued domain's task: one move of a1 from p1 to p2
(define (problem glued-1)
  (:domain glued)
  (:objects a1 p1 p2)
  (:init (aircraft a1) (place p1) (place p2) (at a1 p1))
  (:goal (exists (?x) (and (at?x p2) (moved ?x)))))
