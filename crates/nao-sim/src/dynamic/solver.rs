//! The physics settings of the dynamic robot's world: step, solver iterations and PGS sweeps,
//! and what each costs (issue 12's speed). [`room_world`] builds a world with them, [`configure`]
//! sets them on a world built elsewhere; the values are [`DynamicParams`]'s.
//!
//! The measured history that chose them:
//!
//! - **Joints**: revolute joints are *impulse* joints (`GenericJoint` with
//!   `LOCKED_REVOLUTE_AXES`, free axis `AngX`, `local_frame1` = parent-body-from-joint ×
//!   rotation(x → axis), `local_frame2` = rotation(x → axis)), the choice after measuring
//!   both (`examples/dyn_probe.rs`, standing 5 s after a 1 s settle, 2 ms, 8 iterations,
//!   kp 200, this shared 2-core machine): multibody joints ([`DynamicParams::multibody`])
//!   cost 1.78 ms a step (1.1× real time; kd 0.5), drift 0.65–4.9 mm and still move at
//!   5–19 mm/s at the end (kd 0.1 / 0.5); impulse joints cost 0.13–0.15 ms (13–15×), drift
//!   0.03–0.10 mm and end below 0.1 mm/s — as RUST_NOTES found (1.74 vs 0.17 ms).
//! - **Step and iterations** (60 s standing, kp 200, kd 0.1, drift after the first second /
//!   largest tilt): 1 ms / 8 it: 0.08 mm / 0.013 rad; 2 ms / 4: 0.35 mm / 0.018; 2 ms / 6:
//!   0.24 mm; **2 ms / 8: 0.24 mm / 0.015, the default**; 2 ms / 12: 0.14 mm; 5 ms / 8:
//!   0.73 mm / 0.020; 5 ms / 12: 0.26 mm. The cost a step grows about linearly with the
//!   iterations: 79 / 113 / 147 / 212 µs for 4 / 6 / 8 / 12 at 2 ms, and about the same per
//!   step at 5 ms (measured at load ~3 on this machine; 2 ms / 8 is 13× real time, 5 ms / 12
//!   about 24×).
//! - **Cost of the whole world** (`examples/profile_step.rs world 8`, the dynamic World with
//!   the bottom camera at 15 fps, the thread's CPU time per simulated second, median of 8,
//!   this shared 2-core machine at load 11–13, the binaries before and after run alternately,
//!   3–4 runs each): **2 ms / 8 (the default): standing 60–65 ms (15.5–16.7× real time),
//!   walking at full speed 78–84 ms (12–13×), kneeling in the bow 68–76 ms (13–15×)**,
//!   against 80–87 / 96–107 / 84–96 ms before session 7 (the same code measured 66–72 /
//!   82–89 / 72 ms at load 3–5 then); without rendering 54 / 64 / 56 ms (before: 71 / 79 /
//!   73). The
//!   gains: joint limit rows handed to rapier only near a limit ([`super::motors`], exact), rapier
//!   built in one codegen unit (the workspace's release profile), and the YUYV conversion
//!   reading its noise in contiguous runs (`render/sensor.rs`, the same bytes; a reused room
//!   is also copied back only where the solids were drawn, `render/mod.rs`). The room is
//!   rendered for 10 of 114 frames standing, 1 of 114 kneeling, every frame walking (the
//!   renderer's pose tolerance). Where the time goes (callgrind,
//!   `valgrind --tool=callgrind target/release/examples/profile_step world 1`, ~14 simulated
//!   s, inclusive): 17.42 G instructions before, 15.11 G after: rapier's step 81 % — building
//!   the 26 joints' constraint rows anew at each of the 8 solver substeps 36 % (42.6 %
//!   before; `JointConstraintBuilder::update`: the rows and their Gram–Schmidt
//!   orthogonalisation, ~3,000 instructions per joint and substep; rapier has no cheaper path
//!   for motorised joints: its SIMD joint path takes no motors in 3D and only colours of
//!   ≥ 64 joints), the solve 26 %, collision detection a few %; the renderer 15 % (the room
//!   8 %, the YUYV conversion 3 %, copying the room's image 2 %); the walking engine, the
//!   motors (with the limit check 0.7 %), the sensors and the link poses small (so caching the
//!   world's link poses would not show). The cost is thus ~linear in the substeps per
//!   simulated second (dt⁻¹ × iterations). Cheaper settings against all dynamic tests
//!   (`cargo test --release -p nao-sim --test dynamic --test dynamic_walk --test
//!   dynamic_world --test dynamic_world_motions --test dynamic_motions --test dynamic_kneel
//!   --test dynamic_grasp
//!   --test dynamic_heat`): 2 ms / 7 passed in session 7 (11.4 % fewer instructions in
//!   rapier) but fails session 8's code (the world's kneeling thumb ends 6.5 mm from a
//!   motion-plane target, the test allows 6);
//!   every larger step tried fails the 1 m walk (it overshoots: the test allows 1.01× of the
//!   1.082 m planned) and a kneeling test: 2.5 ms / 6, 7, 8 walk 1.124 / 1.123 / 1.101 m
//!   (and at 6 and 7 the kneeling bow leaves the thumb's target out of view, at 8 the world's
//!   kneeling hand lifts off the floor; at 6 the 5 cm cube test of `dynamic_grasp` fails
//!   too); 5 ms / 12, 14, 16 walk 1.11–1.12 m and the kneeling bow leaves p_o out of view or
//!   its hold fails; 2 ms / 6 walks 1.110 m; 5 ms / 8 and 10 ms / 12 fall walking. (The
//!   substep count is not the whole story: 2.5 ms / 8, 3200 substeps a second, fails where
//!   2 ms / 7, 3500, passes.) The 20× (≤ 50 ms with rendering)
//!   is not reached: at today's cost per substep it needs about 3000 substeps a second
//!   standing and 2200 walking (this machine at load 11–13), and every setting below 3500 tried
//!   fails the walk or a kneeling test.
//! - **Session 8: fewer substeps with more PGS sweeps, and rapier's SIMD joint path.**
//!   Instructions per simulated second with rendering (callgrind, `profile_step world 1`
//!   with `--dump-before=profile_step::cpu_time`: one dump per timed second), standing /
//!   walking / kneeling: 2 ms / 8 / 1 sweep (the default) 0.767 / 0.938 / 0.827 G (the
//!   renderer 0.161 G of the walking second); 4 substeps × 3 sweeps 0.586 / 0.718 G (−24 %);
//!   5 × 2 −18.5 % over the whole run; 8 × 1 with the SIMD joint patch (`docs/patches/`,
//!   not applied: the motorised revolute joints solved four at a time)
//!   0.630 / 0.845 / 0.734 G (−18 / −10 / −11 %); both 0.521 / 0.689 G (−32 / −27 %: about
//!   41 / 58 ms, still short of 50 ms walking). None is the default, because each moves a
//!   test tuned to this solver: `dynamic_grasp` fails (4 × 3 and 5 × 2: the 2.5 cm cube ends
//!   held by the fingers alone, the hand too high loses its finger contact; 6 × 2 also the
//!   frictionless hand; session 10 showed the finger spring is not the cause, see below);
//!   4 × 2 lets the bow on the left arm
//!   creep 12 mm in 5 s (the test allows 5); the SIMD patch changes only the Gauss–Seidel
//!   order, and of all the dynamic tests only `a_cube_under_a_hand_too_high_is_not_held`
//!   fails (the cube rocks on the fingertips and is off them at the instant the test looks;
//!   not held either way). Also measured: no stabilisation pass (`num_internal_stabilization
//!   _iterations` 0) walks 0.966 m with a 0.23 rad heading error (fails); joint warm-starting
//!   with 5 or 6 substeps overshoots the walk (1.134 / 1.109 m); CCD costs nothing measurable
//!   (collision detection is ~3 % in all). Walking needs ≤ ~0.59 G a second for 50 ms here.
//! - **Session 9: the cost outside rapier's solver** (callgrind as above, one simulated
//!   second, standing / walking / kneeling): rapier's step 690 / 756 / 722 M instructions, its
//!   solver 664 / 723 / 691 M (87 / 80 / 84 % of the second); the rest of its step 26 / 33 /
//!   31 M (narrow phase 16–21 M, the foam hook 4.1–4.5 M, the cubes' CCD ≤ 3.5 M, broad phase
//!   < 0.5 M). All of ours outside rapier and the renderer: 16 / 18 / 14 M (2 %; the motors'
//!   limit check 7.8–8.3 M, the link and joint reads 5 M, sensors 2.5 M, walking engine and
//!   forward kinematics 2–3 M, heat 0.26 M, allocations < 1 M). The renderer 64 / 150 / 94 M
//!   → 57 / 128 / 85 M: the room's loop in SIMD lanes and box faces shaded once a frame
//!   (`render/mod.rs`; the same bytes). The whole second 0.769 / 0.925 / 0.829 G →
//!   **0.763 / 0.903 / 0.821 G**; `naopick trial --seed 3 --physics dynamic --json` is
//!   identical. Not measurable in time here (load 12–15; `profile_step world 6`, CPU time,
//!   alternately: before 61–63 / 84–85 / 72–76 ms, after 61–63 / 83–93 / 69–79 ms; criterion's
//!   wall-clock medians at that load are 3–8× these, so none is quoted). 20× stays a solver
//!   question (walking needs its solver ~43 % cheaper); no physics change was adopted.
//! - **Session 10: why 4 × 3 fails `dynamic_grasp`** (`examples/motor_rig.rs`, a hinge
//!   holding a constant load 4 s at 2 ms): the arm's motor (kp 200, 1 kg, 2.7 N·m) gives
//!   125.6 N·m/rad at 8 × 1 (share 0.628), 155.6 at 4 × 3 (0.778), 134.3 at 5 × 2 (0.671);
//!   the hand's finger spring (kp 0.3, kd 0.003, the URDF's 10 g finger body with its centre
//!   of mass 20 mm out, 0.05 N·m) gives 0.300 N·m/rad, exactly kp, at every setting tried
//!   (8 × 1, 8 × 4, 1 × 1, 1 × 8, 4 × 3, 5 × 2): its row is soft enough that one sweep solves
//!   it. So there is no finger spring to re-derive; session 8's explanation (more sweeps
//!   stiffen the finger spring) was wrong. At 4 × 3 (share 0.78 in the heat model) the two
//!   failures are contact classifications at one instant, not changed outcomes: the 2.5 cm
//!   cube is lifted 4.9 cm and carried, its fingers loaded (1.5 N) but no thumb or palm
//!   contact loaded in the last step, so [`super::hand::Grip::holds`] says no; the 5 cm cube
//!   under the hand too high is still not lifted (0.9 mm), but the thumb or palm also touches
//!   it while the fingers close (0.28 N), which the test's first assertion excludes. Not
//!   adopted: a holding rule over the whole cycle instead of the last step would be the next
//!   thing to try, and it also decides the closed loop's hand check.
//! - **Session 11: "held" over the 10 ms cycle** ([`super::hand::CycleGrips`]: finger and
//!   thumb-or-palm contacts loaded in most of the cycle's 5 steps, no fixed body in any).
//!   At 8 × 1 all of `dynamic_grasp` passes. At 4 × 3 the 2.5 cm cube is now held; the hand
//!   too high still lifts nothing (rise 0.9 mm) but its wrist rests on the cube in most steps
//!   (finger squeeze 0.22 N). The blocker is now the walk: `dynamic_walk`'s
//!   `a_fine_positioning_step_ends_at_its_goal` walks (0.016, 0.003) m for the goal
//!   (0.03, −0.03) m at 4 × 3 (the test allows 1 cm); every other dynamic test passes. 5 × 2
//!   misses the goal (0.06, 0) by 1.1 cm and, in `dynamic_grasp`, the closing fingers touch
//!   the small cube in too few steps of a cycle. Closed loop at 4 × 3 (share 0.78, seeds
//!   1–10): 0/10, pushed away 3, hand check false positive 2, hand empty 2, fell 3, against
//!   8 × 1 on main: fell 3, false positive 2, hand empty 4, pushed 1. Not adopted; the
//!   default stays 2 ms / 8 iterations / 1 sweep, 0.763 / 0.903 / 0.821 G instructions per
//!   simulated second standing / walking / kneeling (session 9; the rule adds one contact
//!   scan of the hand's colliders a step).
//! - **Session 13: a whole closed-loop trial** (`examples/profile_trial.rs`, callgrind on
//!   seed 1's first 10 simulated s): 0.924 G instructions per simulated second, rapier's step
//!   0.716 G of it (the joints' rows rebuilt each substep 0.318 G, the solve 0.228 G), the
//!   renderer 0.187 G (the moving head re-renders the room every frame), the World's own
//!   code 0.018 G, vision and the controller 0.003 G: the trial does no costly work that
//!   `profile_step world` lacks, and its lower speed in wall time is the machine's load.
//!   The renderer's solid pixels in SIMD lanes (bit-identical) bring the trial to 0.902 G.
//!   The whole of seed 2 (95.9 s): 1.02 G a second, rapier 75 %, the renderer 16 %, the
//!   hand path's inverse kinematics 6.4 % (450 calls of `ik_right_thumb_oriented`, 12.9 M
//!   instructions each: full-body forward kinematics six times an iteration).
//! - **Session 14: rapier's stages, and the settings measured against behaviour**
//!   (callgrind, `profile_step world 1 phase=P` with `--dump-before=profile_step::cpu_time`,
//!   one simulated second, standing / walking / kneeling, 2 ms / 8 / 1): 0.763 / 0.904 /
//!   0.874 G instructions. rapier's step 690 / 756 / 713 M: the joints' rows rebuilt each
//!   substep 316 / 316 / 325 M (41 / 35 / 37 %), the solve passes 224 / 247 / 230 M (joint
//!   rows 152 / 152 / 155 M, contact rows 47 / 70 / 50 M), contact constraints built 28 / 42 /
//!   30 M, the rest of the solver worker (bodies, integration) 90 / 96 / 91 M; collision
//!   detection 16 / 19 / 22 M (the narrow phase nearly all, broad phase < 0.5 M), the cubes'
//!   CCD 0 / 3.5 / 0 M, world mass properties 3.3 M, islands 0.25 M, no query pipeline.
//!   The renderer 56 / 128 / 147 M (kneeling: the robot's own arm in view, solids 70 M), ours
//!   15–20 M. Collider pairs (`examples/profile_pairs.rs`, seeds 1–5, 9,311 observations):
//!   of the 157 pairs the narrow phase held, 96 never had a contact point (half of the
//!   pair-observations: the arms' lower parts against the torso and head, the upper arms
//!   against the legs, most leg-against-leg pairs; smallest distances 2.3–9 cm). The whole
//!   narrow phase is 2–2.5 % of the second, so filtering them would save at most ~1 %; not
//!   done (a motion bringing a hand to the chest would then pass through it). The upper arms and the torso have contact points
//!   (within the prediction distance) at every observation, RBicep–torso touches (distance
//!   0), Head–RBicep in 25 %: these give contact rows every substep. The foam hook's patch
//!   radius computes each corner's angle once ([`super::foam`], the same bits): the hook 4.1 → 1.5 M,
//!   the standing second 0.763 → 0.761 G (the trial JSONs of seeds 1–3 identical).
//!   Behaviour-changing settings, none adopted (the lead decides), step / iterations / PGS
//!   sweeps → instructions per simulated second standing / walking / kneeling (as above); the
//!   60 s stand (`DT= IT= PGS= dyn_probe 60`: drift after the first second, largest tilt,
//!   end speed); the 1 m walk (`walk_accuracy 10 0.1`, `ONLY=0`: straight at vx = 1, 10
//!   seeds, push σ 0.1 N·s, friction ± 10 %, planned 1.122 m: walked x mean ± σ, heading);
//!   the kneeling bow's slip (`bow_slip 20 kneel`: e's mean x and σ (x, y), mm); the closed
//!   loop, `naopick trial --seed 1..10 --physics dynamic --params assets/params_sim.toml
//!   --sim-params S` (stand-ups that did not fall, outcomes; no success anywhere):
//!   - 2 ms / 8 / 1 (default): 0.763 / 0.904 / 0.874 G; 0.231 mm, 0.0149 rad, 3.3e-4 m/s;
//!     1.088 ± 0.003 m, −0.073 rad; −207, σ (3.2, 7.7); stand-ups 17 / 18, hand empty 5,
//!     false positive 3, fell 1 (in a stand-up), lost walking 1 (as main's).
//!   - 2 ms / 7 / 1: 0.699 / 0.825 / 0.784 G (−8 / −9 / −10 %); 0.227 mm, 0.0153 rad,
//!     4.3e-4; 1.116 ± 0.001 m, −0.025 rad; −215, σ (5.9, 8.4); stand-ups 14 / 14, false
//!     positive 5, hand empty 3, lost walking 2.
//!   - 2 ms / 6 / 1: 0.634 / 0.745 / 0.732 G (−17 / −18 / −16 %); 0.239 mm, 0.0157 rad,
//!     4.9e-4; 1.158 ± 0.001 m (overshoots, 1.03 of the plan), −0.032 rad; −223, σ (7.6,
//!     7.6); stand-ups 18 / 18, hand empty 5, lost walking 4, false positive 1.
//!   - 2 ms / 4 / 3: 0.577 / 0.688 / 0.608 G (−24 / −24 / −30 %); 0.515 mm, 0.0168 rad,
//!     5.8e-4; 1.066 ± 0.004 m, −0.031 rad; −188, σ (4.3, 6.4); stand-ups 13 / 13, false
//!     positive 5, hand empty 3, lost walking 2.
//!   - 2 ms / 5 / 2: 0.640 / 0.729 / 0.650 G (−16 / −19 / −26 %); 0.446 mm, 0.0166 rad,
//!     4.8e-4; 1.067 ± 0.007 m, −0.026 rad; −191, σ (5.4, 6.1); stand-ups 12 / 15 (three
//!     falls standing up), hand empty 4, false positive 3, fell 3.
//!   - 2.5 ms / 8 / 1: 0.652 / 0.759 / 0.717 G (−15 / −16 / −18 %); 0.247 mm, 0.0155 rad,
//!     5.2e-4; 1.147 ± 0.001 m (1.02 of the plan), −0.003 rad; −218, σ (7.1, 8.9); stand-ups 12 / 13,
//!     hand empty 4, false positive 2, lost walking 2, fell 1, pushed away 1.
//!   - Cost only: 2 ms / 4 / 1 walking 0.578 G (−36 %), the nearest to the ~0.55 G that 20×
//!     needs, 2 ms / 4 / 2 0.627 G (−31 %); session 8 found 4 × 2 lets the bow creep 12 mm
//!     in 5 s. (A 4 ms step does not divide the 10 ms cycle: the parameters refuse it.)
//!
//!   The walk's distance and heading move with every setting (the walking engine's gains and
//!   the dynamic tests were tuned at 8 × 1), so any change of the default needs the walk
//!   re-tuned; the bow's slip moves by up to 19 mm in its mean; 5 × 2 falls in stand-ups.
//!   The closed loop's CPU time per simulated second was 70–96 ms for every setting (load
//!   10–14: noise).
//! - **Session 15: the cheaper settings with the current grasp.** Closed loop
//!   `naopick trial --seed N --physics dynamic --params assets/params.toml --sim-params
//!   S` (S holds only `[dynamic]`'s `dt`, `iterations`, `pgs_iterations`), seeds 1–10,
//!   successes and the failures:
//!   - 2 ms / 8 / 1 (default): 10 / 10.
//!   - 2 ms / 9 / 1 (the control: more substeps): 9 / 10 (a hand-check false positive);
//!     seeds 11–20 8 / 10 (hand empty 2; main 9 / 10).
//!   - 2 ms / 7 / 1: 6 / 10 (false positive, hand empty, fell standing up, lost walking).
//!   - 2 ms / 6 / 1: 5 / 10 (hand empty 3, pushed away 2).
//!   - 2 ms / 5 / 1: 6 / 10 (hand empty 2, fell standing up 1, lost walking 1).
//!   - 2 ms / 4 / 1: 3 / 10 (fell 5, each in the stand-up after a grasp; pushed away 2).
//!   - 2.5 ms / 6 / 1: 7 / 10 (false positive, fine positioning failed, hand empty); seeds
//!     11–20 6 / 10 (false positive 2, hand empty, pushed away) (main: 9 / 10).
//!   - 2.5 ms / 5 / 1: 0 / 3, stopped there (fine positioning failed, pushed away, fell).
//!
//!   Instructions per simulated second (callgrind as in session 14; standing / walking /
//!   kneeling): 2.5 ms / 6 / 1 0.554 / 0.622 / 0.675 G (−27 / −31 / −23 %; the room is
//!   re-rendered for 13–14 of 14 frames, against 10 / 1 of 114 standing / kneeling at 8 × 1
//!   (session 7): the robot no longer rests within the renderer's pose tolerance; the
//!   renderer 115 M standing);
//!   2 ms / 5 / 1 0.577 / 0.655 G standing / walking. 2.5 ms / 6 / 1 against behaviour:
//!   60 s stand (`DT=0.0025 IT=6 PGS=1 dyn_probe 60`) drift 0.264 mm, largest tilt 0.0162
//!   rad, end speed 4.6e-4 m/s; the 1 m walk (`A_FRIC=0.1 ONLY=0 walk_accuracy 10 0.1`)
//!   1.174 ± 0.026 m (1.049 of the 1.122 m plan; 8 × 1: 1.088 ± 0.003), heading −0.032 ±
//!   0.171 rad; the kneeling bow's e (`THREADS=1 bow_slip 20 kneel`) mean x −237 mm, σ
//!   (54.9, 31.5) mm, worst hold margin −1.8 mm (8 × 1, the same binary:
//!   −194 mm, σ (3.3, 7.9) mm, worst margin 30.8 mm). No cheaper setting keeps
//!   the closed loop, and even 9 × 1 gives 17 / 20 against main's 19 / 20: the closed
//!   loop's result is partly fit to 8 × 1's exact motion. Of the 23 failures at 4–7 / 1 and 2.5 ms / 6 / 1 (seeds
//!   1–10), 7 were an empty hand, 7 falls (all in the stand-up after a grasp), 4 a cube
//!   pushed away, 2 false positives, 2 lost walking, 1 fine positioning: mostly the grasp
//!   (`assets/params.toml`'s geometry was searched at 8 × 1) and the stand-up, not
//!   the walk. So re-tuning the walk alone would not bring them back, and the default stays
//!   2 ms / 8 / 1. Matching the motors' stiffness per setting is no principled re-tune
//!   either: `examples/motor_rig.rs` shows the rig's static stiffness is not monotone in kp
//!   or in the iterations (see its doc). The closed loop's CPU time per simulated second
//!   (user time over simulated time, load 9–15: noisy) was 73 / 85 / 105 / 108 / 113 / 125
//!   ms at 4 / 5 / 6 / 7 / 8 / 9 iterations, 85 ms at 2.5 ms / 6.
//! - **Session 16: where the kneeling bow spreads at 2.5 ms / 6 / 1** (`TRACE=0 THREADS=1
//!   bow_slip 20 kneel`, the torso's floor frame at each keyframe's end). Up to `kn_lean` the
//!   bows agree within 3 mm at both settings. In `kn_knees` (the ankles stretched from the
//!   toes) the right foot lifts first and the body swings on the left foot to a heading of
//!   −0.5 rad and 10 cm forward (tilt 1.42 rad) before the shins land: at 2 ms / 8 / 1 it comes
//!   back to the same place every time (x at that keyframe's end σ 3 mm); at 2.5 ms / 6 / 1
//!   the torso's x spreads σ 61 mm there, and 5 of 20 bows end rolled onto the right arm
//!   (4) or the head (1). The same event at 2 ms / 9 / 1: σ (3.5, 7.6) mm, no spread; at 2.5
//!   ms / 5 / 1 σ (48.2, 19.9) mm. `kneel_down_tucked` (`assets/postures_dynamic.toml`: the
//!   knees lowered first, `kn_drop`, then the ankles) swings only to −0.23 rad and 5 cm
//!   (`MOTION=kneel_down_tucked`): σ (2.9, 7.5) mm at 2 ms / 8 / 1, (2.5, 7.4) at 2 ms / 9 / 1,
//!   (2.8, 8.7) at 2.5 ms / 6 / 1, (6.0, 8.5) at 2.5 ms / 5 / 1; no bow rolls over.
//!   But the closed loop (`naopick trial --seed 1..20 --params assets/params.toml
//!   --sim-params S`) does not follow: with it played for BowDown, 2 ms / 8 / 1 13/20 (hand
//!   empty 5, lost walking 2; `kneel_down` 19/20) and 2.5 ms / 6 / 1 14/20 (fell 4 in the
//!   sit-up or stand-up, hand empty 2; `kneel_down` 13/20: false positive 3, hand empty 2,
//!   pushed away 1, fine positioning 1, no fall in a bow). The tucked bow ends 12 mm to the
//!   right and 0.06 rad to the left of `kneel_down`'s end, and the grasp's geometry
//!   (`assets/params.toml`) was fit to `kneel_down`'s end at 2 ms / 8 / 1. So the
//!   bow's spread is not what limits the cheap setting's closed loop: the grasp is (at 2.5 ms
//!   / 6 / 1 no closed-loop trial fell in a bow even with `kneel_down`, which starts there
//!   from the walker's stance). `[play] bow_down` stays `kneel_down`, the default stays 2 ms /
//!   8 / 1. How fit the grasp is (seeds 1–20, `[grasp] target_offset_px` (20, −25) px instead
//!   of (35, −25), a file extending params.toml): `kneel_down` 16/20 at 2 ms / 8 / 1
//!   (hand empty 4), 14/20 at 2.5 ms / 6 / 1 (hand empty 4, false positive 2); the tucked bow
//!   16/20 at 2 ms / 8 / 1: 15 px of the s* offset move the closed loop by 3–6 of 20.
//! - **Session 17: rapier's SIMD joint path applied** (`vendor/rapier3d`, the patch of
//!   `docs/patches/`; [`DynamicParams::simd_joints`] sets rapier's `min_simd_color_joints` to 2,
//!   off leaves upstream's 64, under which the closed-loop JSON of seeds 1–3 is byte for byte
//!   stock rapier's). Instructions per simulated second (callgrind as in session 14, this
//!   code), standing / walking / kneeling, off → on: 2 ms / 8 / 1 0.761 / 0.901 / 0.903 G →
//!   0.620 / 0.817 / 0.791 G (−18.5 / −9.4 / −12.4 %; walking: the joints' rows rebuilt 316 →
//!   197 M, the joints' colours of a few joints, cut at row-signature boundaries, fill the
//!   four lanes partly); on at 2 ms / 6 / 1 0.526 / 0.675 / 0.698 G, at 2 ms / 5 / 1 0.489 /
//!   0.582 / 0.594 G, at 2.5 ms / 6 / 1 0.470 / 0.550 / 0.593 G, the only setting measured
//!   that reaches ~0.55 G walking. `cargo test --release -p nao-sim` with it on: all pass but
//!   `hand_check`'s false-positive scenario, whose trial (seed 2012006036) now holds the cube
//!   at the first close (with it on, seed 10's first close shows that scenario: the cube 4.6 cm
//!   beyond the thumb tip, blob 0.23 faces, fingers at their stop). Closed loop (`naopick
//!   trial --seed N --params assets/params.toml`), off / on: seeds 1–20 19/20 / 17/20
//!   (on: hand empty 1, lost cube walking 2), seeds 21–40 16/20 / 15/20; `naopick experiment
//!   --trials 50 --seed 2013 --params assets/params.toml --threads 1` 40/50
//!   (ba88dd2's binary re-run, fell 6) / 36/50 (fell 10, pushed away 2, lost walking 1, false
//!   positive 1). At 2.5 ms / 6 / 1 on, seeds 1–20: 8/20 (fell 4, hand empty 3, pushed away
//!   3). (Session 15's control, 2 ms / 9 / 1 off, also lost trials: 17/20.) So no setting is both
//!   ≤ 0.55 G and as successful as 2 ms / 8 / 1 off, and the SIMD path at 8 × 1, though the
//!   same rows, loses closed-loop trials (the grasp and stand-up were fit to the scalar
//!   order): it stays off, the default 2 ms / 8 / 1 with scalar joints.
//! - **Session 18: a phase-adaptive solver** ([`super::PhaseSolverParams`],
//!   `[dynamic.phase_solver]`): a cheap setting while the walking engine holds the legs and the
//!   hand is open, the accurate one while a recorded motion plays (bow, the grasp in the bow,
//!   sit-up, stand-up) or the hand is closed; switched between cycles. Off (the default) the
//!   closed-loop JSON of seed 3 is byte for byte main's. Where a whole trial's time goes
//!   (`examples/profile_trial.rs`, `params.toml`, main's physics; callgrind
//!   `valgrind --tool=callgrind target/release/examples/profile_trial SEED`): seed 1 62.4 s,
//!   59.0 G instructions, **0.945 G a simulated second**; seed 3 50.5 s, 48.5 G, **0.961 G**.
//!   By controller state (simulated s; callgrind's CPU per simulated second relative to the
//!   trial's), seed 1: Search 24.1 s (the robot mostly stands, turning its head), Walk 7.5 s,
//!   FinePosition 9.9 s, BowDown 11.2 s, Grasp 6.3 s (1.21× the trial's rate: the hand path's
//!   inverse kinematics), SitUp 3.1 s; seed 3: Walk 18.1 s, FinePosition 10.7 s, BowDown 11.2
//!   s, Grasp 5.8 s, SitUp 3.1 s. The robot stands or walks on its feet 60–67 % of a successful
//!   trial; the bow, grasp and sit-up (~20 s) cost 0.87–1.15 G a second whatever the cheap
//!   setting does: 19.7 G in each of the two trials, 0.32 / 0.39 G per simulated second of
//!   the whole trial, so issue 12's 0.55 G would need the on-feet phases at 0.35 / 0.27 G a
//!   second, below every setting measured (2.5 ms / 6 / 1 with SIMD joints walks at 0.55 G). The renderer is 15.6 % of seed 1 (the room 7.6 %, the boxes 3.4 %, YUYV
//!   2.8 %; the room drawn anew for 831 of 911 frames, the head moving), rapier's step 78.8 %,
//!   the joints' rows 33.7 %. Measured (seed 1, callgrind): 2.5 ms / 6 / 1 while standing and
//!   walking (walk-to included) 0.740 G a simulated second (−22 %; 69.5 s, 51.5 G), with
//!   the SIMD joints too 0.695 G (−26 %; 70.8 s, 49.2 G; the on-feet phases at ~0.62 G a
//!   second: the trial's controller, vision and a renderer drawing the room anew for 959 of
//!   1037 frames come on top of `profile_step`'s 0.47 / 0.55 G). Closed loop (`naopick trial --seed 1..20 --params
//!   assets/params.toml --sim-params S`, S holding only `[dynamic.phase_solver]`;
//!   main 19/20): 2.5 ms / 6 / 1 standing and walking 14/20 (hand empty 3, pushed away 2, lost
//!   walking 1); the same with the walk-to accurate 13/20 (pushed away 4, hand empty 3); only
//!   while the legs walk (`standing = false`) 13/20 (pushed away 4, hand empty 2, lost walking
//!   1; cheap only 35 % of seed 1's cycles: the search stands); that with the walk-to accurate
//!   14/20 (pushed away 4, hand empty 1, false positive 1). Seeds 7 and 13 fail in most of these
//!   by "pushed away", seed 7 in the approach walk itself (the walk at 2.5 ms / 6 / 1 goes
//!   1.05 of its plan, session 15, and walks into the cube); main succeeds on both at the first
//!   attempt. So the cheap walk is not only cheaper: the closed loop's approach is fit to the
//!   accurate walk. The controls: 2 ms / 4 / 3 only while the legs step, walk-to accurate,
//!   16/20 (hand empty 3, lost walking 1); a *more* accurate 2 ms / 9 / 1 only while the legs
//!   step 15/20 (hand empty 4, false positive 1). Any change of the walk's exact motion loses
//!   3–6 of these 20 trials, a cheaper one or not. It stays off.
//! - **Session 20: cheap only while standing still** ([`super::PhaseSolverParams::stepping`]
//!   false): the search and the wait in `Cool` stand, about half of a warm session's simulated
//!   time. Standing 60 s after a 2 s walk (CPU per standing second on this machine, load ~3,
//!   the room's image reused): 2 ms / 8 / 1 113 ms; 2.5 ms / 6 / 1 with SIMD joints 63 ms;
//!   5 ms / 12 / 1 with SIMD 59 ms; 5 ms / 10 / 1 SIMD 50–56 ms; 10 ms / 16 / 1 41 ms. The
//!   robot stands at all of them (torso drift 0.2–1.0 mm over 60–120 s; 5 ms / 4 and 10 ms / 8
//!   drift 6–7 mm). But the motors heat differently: after 60 s the hottest housing is 35.1 °C
//!   at 2 ms / 8 / 1 and 36.0 °C at 2.5 ms / 6 and 5 ms / 12 (both 2 400 substeps a second; the
//!   shoulder and elbow rolls), 40.7 °C after 120 s at 5 ms / 10. The cause is the heat model,
//!   not the physics: the motors' rows apply the same torque at every setting
//!   ([`super::DynamicNao::applied_motor_torques`]: RMS over the joints 1.017 / 1.021 /
//!   1.021 N·m, the knees 0.665–0.670 N·m), but the heat comes from the commanded torque kp ×
//!   the position error the solver leaves (RMS 1.18 at 2 ms / 8, 1.51 at 2.5 / 6 and 5 / 12:
//!   the shoulder rolls 0.28 → 0.48 N·m while they apply 0.105), scaled by
//!   `solver_stiffness_share` (`examples/motor_torque.rs`; the test
//!   `the_motors_applied_torque_does_not_depend_on_the_solver`). The cheap standing would warm
//!   the arms by ~1 K a minute that the physics does not, which lengthens `Cool`, so it stays
//!   off. [`super::thermal::HeatTorque::Applied`] heats with the applied torque instead
//!   (solver-independent; not the default: every measurement was made with the estimate, and
//!   the legs' applied torque is ~1.6× it). With it, `naopick experiment --trials 50 --seed
//!   7171 --threads 1`: 41/50 (main 40/50), 9108 s simulated, 96.4 ms CPU a simulated second;
//!   with it and the cheap standing (5 ms / 12 / 1, SIMD joints, `stepping` false): 40/50,
//!   11782 s simulated (86 attempts against 75), 65.6 ms CPU a simulated second (−32 %).

use rapier3d::prelude::*;

use super::{DynamicError, DynamicParams};

/// A rapier world for the robot: z-up gravity, the step and solver iterations of `params`,
/// and a floor (a fixed slab whose top face is z = 0, `half_size` m each side of the origin)
/// with friction [`DynamicParams::friction`]. Walls and cubes are the owner's to add.
pub fn room_world(params: &DynamicParams, half_size: f64) -> Result<PhysicsWorld, DynamicError> {
    params.validate()?;
    if !(half_size.is_finite() && half_size > 0.0) {
        return Err(DynamicError::Param { field: "half_size", why: "must be finite and > 0" });
    }
    let mut world = PhysicsWorld::default();
    configure(&mut world, params);
    let h = half_size as f32;
    world.insert(
        RigidBodyBuilder::fixed().translation(Vector::new(0.0, 0.0, -0.05)),
        ColliderBuilder::cuboid(h, h, 0.05).friction(params.friction as f32),
    );
    Ok(world)
}

/// Sets the world's gravity, step and solver iterations from `params`.
pub fn configure(world: &mut PhysicsWorld, params: &DynamicParams) {
    world.gravity = Vector::new(0.0, 0.0, -params.gravity as f32);
    set_step(world, params.dt, params.iterations, params.pgs_iterations, params.simd_joints);
    world.integration_parameters.warmstart_joints = params.warmstart_joints;
    world.integration_parameters.friction_model =
        if params.coulomb_friction { FrictionModel::Coulomb } else { FrictionModel::Simplified };
    world.integration_parameters.contact_recycling = params.contact_recycling;
    world.integration_parameters.friction_in_bias_pass = params.friction_in_bias_pass;
    world.integration_parameters.static_contact_softness.natural_frequency = params.static_contact_hz as f32;
}

/// Sets the world's physics step `dt` (s), solver iterations, PGS sweeps per iteration and
/// joint layout (`simd_joints`: [`DynamicParams::simd_joints`]): what [`configure`] sets from
/// the accurate setting and the phase solver ([`super::PhaseSolverParams`]) switches.
pub fn set_step(
    world: &mut PhysicsWorld,
    dt: f64,
    iterations: usize,
    pgs_iterations: usize,
    simd_joints: bool,
) {
    world.integration_parameters.dt = dt as f32;
    world.integration_parameters.num_solver_iterations = iterations;
    world.integration_parameters.num_internal_pgs_iterations = pgs_iterations;
    // rapier's default is upstream's layout (colors of >= 64 joints); 2 puts the robot's
    // joints on the SIMD path (`vendor/rapier3d/NAOPICK_PATCH.md`)
    world.integration_parameters.min_simd_color_joints =
        if simd_joints { 2 } else { IntegrationParameters::default().min_simd_color_joints };
}
