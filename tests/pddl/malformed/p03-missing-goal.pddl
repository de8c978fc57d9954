(define (problem broken-3)
  (:domain base)
  (:objects a - block h - hand)
  (:init (free h)))
