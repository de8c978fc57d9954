; a robot with two grippers carries balls between rooms (the textbook strips domain, untyped:
; room, ball and gripper are static unary predicates the grounder folds away)
(define (domain gripper)
  (:predicates (room ?r) (ball ?b) (gripper ?g)
               (at-robby ?r) (at ?b ?r) (free ?g) (carry ?o ?g))
  (:action move
    :parameters (?from ?to)
    :precondition (and (room ?from) (room ?to) (at-robby ?from))
    :effect (and (at-robby ?to) (not (at-robby ?from))))
  (:action pick
    :parameters (?obj ?room ?gripper)
    :precondition (and (ball ?obj) (room ?room) (gripper ?gripper)
                       (at ?obj ?room) (at-robby ?room) (free ?gripper))
    :effect (and (carry ?obj ?gripper) (not (at ?obj ?room)) (not (free ?gripper))))
  (:action drop
    :parameters (?obj ?room ?gripper)
    :precondition (and (ball ?obj) (room ?room) (gripper ?gripper)
                       (carry ?obj ?gripper) (at-robby ?room))
    :effect (and (at ?obj ?room) (free ?gripper) (not (carry ?obj ?gripper)))))

;;;; problem
; four balls from rooma to roomb with two grippers: 11 steps at best
(define (problem gripper-4balls)
  (:domain gripper)
  (:objects rooma roomb ball4 ball3 ball2 ball1 left right)
  (:init (room rooma) (room roomb)
         (ball ball4) (ball ball3) (ball ball2) (ball ball1)
         (gripper left) (gripper right)
         (at-robby rooma) (free left) (free right)
         (at ball4 rooma) (at ball3 rooma) (at ball2 rooma) (at ball1 rooma))
  (:goal (and (at ball4 roomb) (at ball3 roomb) (at ball2 roomb) (at ball1 roomb))))
