; both blocks to the plate; b2 obstructs b1 and b1 obstructs b3
(define (problem tamp-two)
  (:domain tamp-pick)
  (:objects b1 b2 b3 - block p1 p2 p3 - pose)
  (:init (at b1 p1) (at b2 p2) (at b3 p3) (obstructs p2 p1) (obstructs p1 p3) (handempty))
  (:goal (and (on-plate b1) (on-plate b3))))
