; a miconic-fulladl task without a plan (for ../shared/pddl-benchmarks/miconic-fulladl/domain.pddl).
; q rides only with an attendant of its own conflict group A: a1 may not be on board at q's floor f6
; and leaves only at f4, where q would be left alone; a2 goes down only, so it cannot carry q up to f6.
; b (group B) may never share the lift with q. the proof needs q, a1 and a2 together, and exact
; conditions: bounds alone let the unknown b be q's attendant.
(define (problem stranded-attendant)
  (:domain miconic)
  (:objects q a1 a2 b - passenger
            f0 f1 f2 f3 f4 f5 f6 f7 f8 f9 - floor)
  (:init
    (never_alone q) (conflict_A q) (origin q f2) (destin q f6)
    (attendant a1) (conflict_A a1) (origin a1 f8) (destin a1 f4) (no-access a1 f6)
    (attendant a2) (conflict_A a2) (going_down a2) (origin a2 f7) (destin a2 f5)
    (attendant b) (conflict_B b) (origin b f1) (destin b f9)
    (above f0 f1) (above f0 f2) (above f0 f3) (above f0 f4) (above f0 f5) (above f0 f6) (above f0 f7) (above f0 f8) (above f0 f9)
    (above f1 f2) (above f1 f3) (above f1 f4) (above f1 f5) (above f1 f6) (above f1 f7) (above f1 f8) (above f1 f9)
    (above f2 f3) (above f2 f4) (above f2 f5) (above f2 f6) (above f2 f7) (above f2 f8) (above f2 f9)
    (above f3 f4) (above f3 f5) (above f3 f6) (above f3 f7) (above f3 f8) (above f3 f9)
    (above f4 f5) (above f4 f6) (above f4 f7) (above f4 f8) (above f4 f9)
    (above f5 f6) (above f5 f7) (above f5 f8) (above f5 f9)
    (above f6 f7) (above f6 f8) (above f6 f9)
    (above f7 f8) (above f7 f9)
    (above f8 f9)
    (lift-at f0))
  (:goal (forall (?p - passenger) (served ?p))))
