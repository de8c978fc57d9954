; bin picking (paper, sec. iii-c): move every block from the bin to the plate with top grasps.
; every pick and place starts and ends at the home configuration (the robot's start): a motion
; ?m goes from home to the approach configuration ?q above a block (and back, reversed), so the
; motion streams stay linear in the number of kinematic solutions.
; the derived predicates bind their head variables with static facts first, so grounding stays
; linear in the facts, not in the objects. static facts come from streams (stream.pddl); fluents: AtPose, Holding, HandEmpty.
(define (domain bin-picking)
  (:requirements :strips :equality :negative-preconditions :derived-predicates
                 :existential-preconditions :disjunctive-preconditions)
  (:predicates
    (Block ?b) (Region ?r)
    (Pose ?b ?p) (Grasp ?b ?g) (Conf ?q) (Traj ?t) (Motion ?m)
    (Kin ?b ?p ?g ?q ?t)            ; ?q above ?b at ?p, ?t the straight approach to the grasp
    (FreeMotion ?q ?m)              ; ?m: home -> ?q with an empty hand
    (HoldingMotion ?b ?g ?q ?m)     ; ?m: home -> ?q holding ?b in grasp ?g
    (Contain ?b ?p ?r)              ; ?b at ?p lies on region ?r
    (CFreeApproach ?b ?p ?g ?b2 ?p2) ; the fingers reaching ?b at ?p with ?g clear ?b2 at ?p2
    (CFreePosePose ?b ?p ?b2 ?p2)    ; ?b at ?p and ?b2 at ?p2 do not overlap
    (CFreeTrajPose ?m ?b2 ?p2)       ; motion ?m clears ?b2 at ?p2
    (AtPose ?b ?p) (Holding ?b ?g) (HandEmpty)
    (On ?b ?r)
    (UnsafeApproach ?b ?p ?g) (UnsafePose ?b ?p) (UnsafeMotion ?m))

  (:derived (On ?b ?r)
    (exists (?p) (and (Contain ?b ?p ?r) (AtPose ?b ?p))))
  (:derived (UnsafeApproach ?b ?p ?g)
    (exists (?b2 ?p2) (and (Pose ?b ?p) (Grasp ?b ?g) (Pose ?b2 ?p2) (AtPose ?b2 ?p2) (not (= ?b ?b2))
                           (not (CFreeApproach ?b ?p ?g ?b2 ?p2)))))
  (:derived (UnsafePose ?b ?p)
    (exists (?b2 ?p2) (and (Pose ?b ?p) (Pose ?b2 ?p2) (AtPose ?b2 ?p2) (not (= ?b ?b2))
                           (not (CFreePosePose ?b ?p ?b2 ?p2)))))
  (:derived (UnsafeMotion ?m)
    (exists (?b2 ?p2) (and (Motion ?m) (Pose ?b2 ?p2) (AtPose ?b2 ?p2) (not (CFreeTrajPose ?m ?b2 ?p2)))))

  ; home -> above ?b, down ?t, close, up ?t, back home holding it
  (:action pick
    :parameters (?b ?p ?g ?q ?t ?m1 ?m2)
    :precondition (and (Kin ?b ?p ?g ?q ?t) (FreeMotion ?q ?m1) (HoldingMotion ?b ?g ?q ?m2)
                       (AtPose ?b ?p) (HandEmpty)
                       (not (UnsafeApproach ?b ?p ?g)) (not (UnsafeMotion ?m1)) (not (UnsafeMotion ?m2)))
    :effect (and (Holding ?b ?g) (not (AtPose ?b ?p)) (not (HandEmpty))))

  ; home -> above ?p holding ?b, down ?t, open, up ?t, back home
  (:action place
    :parameters (?b ?p ?g ?q ?t ?m1 ?m2 ?r)
    :precondition (and (Kin ?b ?p ?g ?q ?t) (Contain ?b ?p ?r) (HoldingMotion ?b ?g ?q ?m1) (FreeMotion ?q ?m2)
                       (Holding ?b ?g)
                       (not (UnsafePose ?b ?p)) (not (UnsafeApproach ?b ?p ?g))
                       (not (UnsafeMotion ?m1)) (not (UnsafeMotion ?m2)))
    :effect (and (AtPose ?b ?p) (HandEmpty) (not (Holding ?b ?g))))
)
