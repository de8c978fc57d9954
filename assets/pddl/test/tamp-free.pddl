; nothing obstructs b1: pick and place suffice
(define (problem tamp-free)
  (:domain tamp-pick)
  (:objects b1 b2 - block p1 p2 - pose)
  (:init (at b1 p1) (at b2 p2) (handempty))
  (:goal (on-plate b1)))
