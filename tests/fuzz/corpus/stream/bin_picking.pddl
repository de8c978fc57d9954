; streams for bin-picking (pddlstream form); each name is bound to a c++ generator in
; engine/tamp/bin_streams.cpp. test streams have no outputs.
(define (stream bin-picking)
  (:stream sample-pose
    :inputs (?b ?r)
    :domain (and (Block ?b) (Region ?r))
    :outputs (?p)
    :certified (and (Pose ?b ?p) (Contain ?b ?p ?r)))
  (:stream sample-grasp
    :inputs (?b)
    :domain (Block ?b)
    :outputs (?g)
    :certified (Grasp ?b ?g))
  (:stream inverse-kinematics
    :inputs (?b ?p ?g)
    :domain (and (Pose ?b ?p) (Grasp ?b ?g))
    :outputs (?q ?t)
    :certified (and (Conf ?q) (Traj ?t) (Kin ?b ?p ?g ?q ?t)))
  (:stream plan-free-motion
    :inputs (?q)
    :domain (Conf ?q)
    :outputs (?m)
    :certified (and (Motion ?m) (FreeMotion ?q ?m)))
  (:stream plan-holding-motion
    :inputs (?b ?p ?g ?q ?t)
    :domain (Kin ?b ?p ?g ?q ?t)
    :outputs (?m)
    :certified (and (Motion ?m) (HoldingMotion ?b ?g ?q ?m)))
  (:stream test-cfree-approach
    :inputs (?b ?p ?g ?b2 ?p2)
    :domain (and (Pose ?b ?p) (Grasp ?b ?g) (Pose ?b2 ?p2))
    :certified (CFreeApproach ?b ?p ?g ?b2 ?p2))
  (:stream test-cfree-pose
    :inputs (?b ?p ?b2 ?p2)
    :domain (and (Pose ?b ?p) (Pose ?b2 ?p2))
    :certified (CFreePosePose ?b ?p ?b2 ?p2))
  (:stream test-cfree-traj
    :inputs (?m ?b2 ?p2)
    :domain (and (Motion ?m) (Pose ?b2 ?p2))
    :certified (CFreeTrajPose ?m ?b2 ?p2))
  (:function (Distance ?q)
    (Conf ?q))
)
