; b1 sits behind b2: picking b1 is unsafe until b2 is pushed aside
(define (problem tamp-obstructed)
  (:domain tamp-pick)
  (:objects b1 b2 b3 - block p1 p2 p3 - pose)
  (:init (at b1 p1) (at b2 p2) (at b3 p3) (obstructs p2 p1) (handempty))
  (:goal (on-plate b1)))
