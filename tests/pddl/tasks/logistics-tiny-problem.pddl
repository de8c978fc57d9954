; the package waits at a with the truck and must go to b: plan load, drive, unload
(define (problem logistics-tiny-1)
  (:domain logistics-tiny)
  (:objects t - truck p - package a b - place)
  (:init (at t a) (at p a))
  (:goal (at p b)))
