; a small tamp-style pick-and-place domain: a block can be grasped only when no other block
; obstructs the approach to its pose. the obstruction is a derived predicate (exists + negation),
; and graspability is derived from its negation (a second axiom stratum). push clears an obstruction.
(define (domain tamp-pick)
  (:requirements :strips :typing :negative-preconditions :equality :existential-preconditions
                 :universal-preconditions :conditional-effects :derived-predicates)
  (:types block pose)
  (:predicates (at ?b - block ?p - pose)
               (obstructs ?q - pose ?p - pose)      ; static: a block at ?q blocks the approach to ?p
               (pushed-aside ?b - block)
               (holding ?b - block)
               (handempty)
               (on-plate ?b - block)
               (unsafe-approach ?b - block ?p - pose)
               (graspable ?b - block))

  (:derived (unsafe-approach ?b - block ?p - pose)
    (exists (?o - block ?q - pose)
      (and (not (= ?o ?b)) (at ?o ?q) (obstructs ?q ?p) (not (pushed-aside ?o)))))

  (:derived (graspable ?b - block)
    (exists (?p - pose) (and (at ?b ?p) (not (unsafe-approach ?b ?p)))))

  (:action push
    :parameters (?o - block ?q - pose)
    :precondition (and (handempty) (at ?o ?q) (not (pushed-aside ?o)))
    :effect (pushed-aside ?o))

  (:action pick
    :parameters (?b - block ?p - pose)
    :precondition (and (handempty) (at ?b ?p) (graspable ?b))
    :effect (and (holding ?b) (not (at ?b ?p)) (not (handempty))))

  ; placing on the plate also releases every pushed-aside mark (a conditional forall effect)
  (:action place-on-plate
    :parameters (?b - block)
    :precondition (holding ?b)
    :effect (and (on-plate ?b) (handempty) (not (holding ?b))
                 (forall (?o - block) (when (pushed-aside ?o) (not (pushed-aside ?o)))))))

;;;; problem
; both blocks to the plate; b2 obstructs b1 and b1 obstructs b3
(define (problem tamp-two)
  (:domain tamp-pick)
  (:objects b1 b2 b3 - block p1 p2 p3 - pose)
  (:init (at b1 p1) (at b2 p2) (at b3 p3) (obstructs p2 p1) (obstructs p1 p3) (handempty))
  (:goal (and (on-plate b1) (on-plate b3))))
