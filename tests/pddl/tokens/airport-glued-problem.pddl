; the glued domain's task: one move of a1 from p1 to p2
(define (problem glued-1)
  (:domain glued)
  (:objects a1 p1 p2)
  (:init (aircraft a1) (place p1) (place p2) (at a1 p1))
  (:goal (exists (?x) (and (at?x p2) (moved ?x)))))
