; one truck carries one package between two places (landmark tests)
(define (domain logistics-tiny)
  (:requirements :strips :typing)
  (:types truck package place)
  (:predicates (at ?x - (either truck package) ?l - place) (in ?p - package ?t - truck))
  (:action load
    :parameters (?p - package ?t - truck ?l - place)
    :precondition (and (at ?p ?l) (at ?t ?l))
    :effect (and (in ?p ?t) (not (at ?p ?l))))
  (:action unload
    :parameters (?p - package ?t - truck ?l - place)
    :precondition (and (in ?p ?t) (at ?t ?l))
    :effect (and (at ?p ?l) (not (in ?p ?t))))
  (:action drive
    :parameters (?t - truck ?from ?to - place)
    :precondition (at ?t ?from)
    :effect (and (at ?t ?to) (not (at ?t ?from)))))

;;;; problem
; the package waits at a with the truck and must go to b: plan load, drive, unload
(define (problem logistics-tiny-1)
  (:domain logistics-tiny)
  (:objects t - truck p - package a b - place)
  (:init (at t a) (at p a))
  (:goal (at p b)))
