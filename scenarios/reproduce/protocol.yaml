# The reproduction's pre-registered protocol (issue 15; docs/reproduction.md, "Protocol").
#
# Everything `colornav reproduce` tests is written here before it runs: the seed sets, the
# statistics, the brains (variants) with their training and test worlds (scenario files, by path
# relative to this file), and per claim the paper's words, the metric, the threshold and direction and the
# nulls. Choose anything on the tuning seeds; the confirmation seeds are for the reported run
# only. If a default changes after a confirmation run, the next confirmation takes fresh seeds:
# move the old set to seeds.retired (the loader refuses a confirmation that reuses one) and keep
# both runs' claims.json in docs/reproduction.md's record.
#
# A verdict is "pass" when the whole 95% interval lies on the claim's side of the threshold,
# "fail" when it lies wholly on the other side, "inconclusive" otherwise. A null is a brain that
# lacks the ability the claim names ("control": the untrained brain of each seed); a metric that
# passes for a null cannot tell the ability apart. A reference is a brain that has it, shown
# beside an ablation claim.
version: 1

seeds:
  tuning: "0:40"
  # 300:340 since the default reflex_hold changed (D13 dropped) after the second confirmation
  # run (200:240, docs/records/confirmation-2026-12-17b*); 200:240 replaced 100:140 when the
  # metrics of 3a (D43) and held-out avoidance (D44) and the targets repeats (D45) changed
  confirmation: "300:340"
  # earlier confirmation sets ("START:STOP"): the confirmation may not reuse them
  retired: ["100:140", "200:240"]

bootstrap:
  resamples: 4000
  seed: 20240605
  confidence: 0.95

# passes per training stage (stages not listed: as in their scenario file)
repeats:
  hexagon-ring: 1
  wide-ring: 2
  narrow-ring: 2
  blocks: 1
  hexagon-ring-final: 2
  # 4, not 2 (D45): claim 3a ("touching two or three times each target until it seeks them")
  # can only be told apart from "not yet" when a target can be met a 4th time
  targets: 4

variants:
  main:
    label: "{preset} preset"
    train: [../corridors.yaml, ../targets.yaml]
    tests: {transfer: ../transfer.yaml, targets: ../targets.yaml, spatial: ../spatial.yaml,
            heldout: heldout/shipped-hues.yaml, hue: hue-only.yaml, hue-swapped: hue-only.yaml,
            angle: spatial-angle.yaml}
    recolour:  # the hue / angle test worlds take the trained hues (issue 15, hue)
      hue: {from: ../targets.yaml}
      hue-swapped: {from: ../targets.yaml, swap: true}
      angle: {from: ../targets.yaml}
  u-frozen:
    label: "ablation: PI proximity learning off (u frozen at u(0), eq. 10 off)"
    brain: {ablation: proximity_frozen}
    train: [../corridors.yaml, ../targets.yaml]
    tests: {spatial: ../spatial.yaml, angle: spatial-angle.yaml}
    recolour:  # the hue / angle test worlds take the trained hues (issue 15, hue)
      angle: {from: ../targets.yaml}
  no-proximity:
    label: "ablation: PI proximity off in attraction (AR takes its column's mean u; D28)"
    brain: {ablation: proximity_ar}
    train: [../corridors.yaml, ../targets.yaml]
    tests: {targets: ../targets.yaml, spatial: ../spatial.yaml,
            hue: hue-only.yaml, hue-swapped: hue-only.yaml, angle: spatial-angle.yaml}
    recolour:  # the hue / angle test worlds take the trained hues (issue 15, hue)
      hue: {from: ../targets.yaml}
      hue-swapped: {from: ../targets.yaml, swap: true}
      angle: {from: ../targets.yaml}
  no-colour:
    label: "ablation: CI/AR/RR learning off"
    brain: {ablation: colour}
    train: [../corridors.yaml, ../targets.yaml]
    tests: {targets: ../targets.yaml, spatial: ../spatial.yaml,
            heldout: heldout/shipped-hues.yaml, hue: hue-only.yaml, hue-swapped: hue-only.yaml,
            angle: spatial-angle.yaml}
    recolour:  # the hue / angle test worlds take the trained hues (issue 15, hue)
      hue: {from: ../targets.yaml}
      hue-swapped: {from: ../targets.yaml, swap: true}
      angle: {from: ../targets.yaml}
  corridors-only:
    label: "null: trained on the corridors only (never touched a target)"
    train: [../corridors.yaml]
    tests: {targets: ../targets.yaml, spatial: ../spatial.yaml,
            heldout: heldout/shipped-hues.yaml, hue: hue-only.yaml, hue-swapped: hue-only.yaml,
            angle: spatial-angle.yaml}
    recolour:  # the hue / angle test worlds take the trained hues (issue 15, hue)
      hue: {from: ../targets.yaml}
      hue-swapped: {from: ../targets.yaml, swap: true}
      angle: {from: ../targets.yaml}
  swapped:
    label: "hue meanings swapped (swapped.yaml)"
    train: [../swapped.yaml]
    tests: {targets: ../swapped.yaml, hue: hue-only.yaml}
    recolour:  # the hue / angle test worlds take the trained hues (issue 15, hue)
      hue: {from: ../swapped.yaml}
    test_stage: {targets: targets}
  literal:
    label: "literal preset (the paper's values)"
    brain: {preset: literal}
    inherit: false
    skip_when_preset: literal
    train: [../corridors.yaml, ../targets.yaml]
    tests: {transfer: ../transfer.yaml, targets: ../targets.yaml, spatial: ../spatial.yaml,
            heldout: heldout/shipped-hues.yaml, hue: hue-only.yaml, hue-swapped: hue-only.yaml,
            angle: spatial-angle.yaml}
    recolour:  # the hue / angle test worlds take the trained hues (issue 15, hue)
      hue: {from: ../targets.yaml}
      hue-swapped: {from: ../targets.yaml, swap: true}
      angle: {from: ../targets.yaml}
  # issue 15, item 5: fresh brains learning one held-out world from scratch (heldout/README.md)
  scratch-maze:
    label: "fresh {preset} brain learning the held-out maze from scratch"
    train: [heldout/maze.yaml]
    tests: {heldout: heldout/maze-targets.yaml}
  scratch-hall:
    label: "fresh {preset} brain learning the held-out hall from scratch"
    train: [heldout/hall.yaml]
    tests: {heldout: heldout/hall-targets.yaml}
  scratch-octagon:
    label: "fresh {preset} brain learning the held-out octagon from scratch"
    train: [heldout/octagon.yaml]
    tests: {heldout: heldout/octagon-targets.yaml}
  scratch-maze-literal:
    label: "null: fresh literal-preset brain learning the held-out maze from scratch"
    brain: {preset: literal}
    inherit: false
    skip_when_preset: literal
    train: [heldout/maze.yaml]
    tests: {heldout: heldout/maze-targets.yaml}
  scratch-hall-literal:
    label: "null: fresh literal-preset brain learning the held-out hall from scratch"
    brain: {preset: literal}
    inherit: false
    skip_when_preset: literal
    train: [heldout/hall.yaml]
    tests: {heldout: heldout/hall-targets.yaml}
  scratch-octagon-literal:
    label: "null: fresh literal-preset brain learning the held-out octagon from scratch"
    brain: {preset: literal}
    inherit: false
    skip_when_preset: literal
    train: [heldout/octagon.yaml]
    tests: {heldout: heldout/octagon-targets.yaml}

  lifelong:
    label: >-
      lifelong: a fresh brain learning on for 300,000 iterations in paper.yaml walked again and
      again (references: the protocol-trained brain frozen, the random walk, Braitenberg)
    train: [../corridors.yaml, ../targets.yaml]  # for the frozen reference only
    tests: {lifelong: ../paper.yaml}
    lifelong: {iterations: 300000, bins: 10, seeds: 20}
  # --- nulls of issue 15 item 3 (docs/model.md D37): a brain that cannot tell hues apart, and
  # two drivers that are no brain at all (colornav.reproduce.null_agents); each runs the same
  # passes and tests as the brain it stands beside, its control the untrained brain of the seed
  hue-blind:
    label: "null: hue-blind brain (every object seen has one hue; learns from contacts)"
    brain: {ablation: hue_blind}
    train: [../corridors.yaml, ../targets.yaml]
    tests: {transfer: ../transfer.yaml, targets: ../targets.yaml, spatial: ../spatial.yaml,
            heldout: heldout/shipped-hues.yaml, hue: hue-only.yaml, hue-swapped: hue-only.yaml,
            angle: spatial-angle.yaml}
    recolour:  # the hue / angle test worlds take the trained hues (issue 15, hue)
      hue: {from: ../targets.yaml}
      hue-swapped: {from: ../targets.yaml, swap: true}
      angle: {from: ../targets.yaml}
  random:
    label: "null: random walk (turns uniform on +-max_turn, no sensing, no learning)"
    agent: random
    train: [../corridors.yaml, ../targets.yaml]
    tests: {transfer: ../transfer.yaml, targets: ../targets.yaml, spatial: ../spatial.yaml,
            heldout: heldout/shipped-hues.yaml, hue: hue-only.yaml, hue-swapped: hue-only.yaml,
            angle: spatial-angle.yaml}
    recolour:  # the hue / angle test worlds take the trained hues (issue 15, hue)
      hue: {from: ../targets.yaml}
      hue-swapped: {from: ../targets.yaml, swap: true}
      angle: {from: ../targets.yaml}
  avoider:
    label: "null: hue-blind reactive avoider (turns away from every object, no learning)"
    agent: avoider
    train: [../corridors.yaml, ../targets.yaml]
    tests: {transfer: ../transfer.yaml, targets: ../targets.yaml, spatial: ../spatial.yaml,
            heldout: heldout/shipped-hues.yaml, hue: hue-only.yaml, hue-swapped: hue-only.yaml,
            angle: spatial-angle.yaml}
    recolour:  # the hue / angle test worlds take the trained hues (issue 15, hue)
      hue: {from: ../targets.yaml}
      hue-swapped: {from: ../targets.yaml, swap: true}
      angle: {from: ../targets.yaml}
  hue-blind-swapped:
    label: "null: hue-blind brain trained on swapped.yaml"
    brain: {ablation: hue_blind}
    train: [../swapped.yaml]
    tests: {targets: ../swapped.yaml, hue: hue-only.yaml}
    recolour:  # the hue world in the swapped hues (issue 15, hue)
      hue: {from: ../swapped.yaml}
    test_stage: {targets: targets}
  random-swapped:
    label: "null: random walk in swapped.yaml"
    agent: random
    train: [../swapped.yaml]
    tests: {targets: ../swapped.yaml, hue: hue-only.yaml}
    recolour:  # the hue world in the swapped hues (issue 15, hue)
      hue: {from: ../swapped.yaml}
    test_stage: {targets: targets}
  avoider-swapped:
    label: "null: hue-blind reactive avoider in swapped.yaml"
    agent: avoider
    train: [../swapped.yaml]
    tests: {targets: ../swapped.yaml, hue: hue-only.yaml}
    recolour:  # the hue world in the swapped hues (issue 15, hue)
      hue: {from: ../swapped.yaml}
    test_stage: {targets: targets}

# claims 1-5 of `main` are also evaluated on this variant (claims_literal.json)
side_by_side: literal

claims:
  - id: "1a"
    group: "1"
    paper: &paper1 >-
      "After several collisions (Fig. 6 (a)), the robot develops a more efficient trajectory
      (Fig. 6 (b)) where it drives suitably the vehicle inside large corridors ... Fig. 6(c)
      shows a trajectory with only two collisions."
    statement: >-
      Obstacle avoidance is learned: last corridor pass has at most 25% of the first pass's
      collisions per 1000 iterations
    metric: last_over_first
    description: >-
      median over seeds of (collisions/1000, last pass) / (collisions/1000, first pass)
    variant: main
    test: training
    threshold: 0.25
    direction: "<="
    nulls: [literal, random, avoider]
  - id: "1b"
    group: "1"
    paper: *paper1
    statement: The last corridor pass has at most 2 collisions per 1000 iterations
    metric: last_pass_collisions
    description: median over seeds of collisions per 1000 iterations in the last corridor pass
    variant: main
    test: training
    threshold: 2.0
    direction: "<="
    # the hue-blind avoider avoids by construction: it has this claim's ability (avoidance,
    # not its learning, which 1a and the heldout-learning claims test): a reference (D42)
    nulls: [literal, random]
    references: [avoider]
  - id: "1c"
    group: "1"
    paper: *paper1
    statement: >-
      The robot keeps travelling through the corridors, neither circling in place nor bouncing
      off the walls: in the last corridor pass, over a stretch of 20 robot radii driven without
      a contact, it gets on average at least 0.6 of that distance from where it was
    metric: last_pass_travel
    description: >-
      median over seeds of the last corridor pass's travel: the mean over windows of 20 robot
      radii of driving of displacement / path length, 0 for a window holding a contact (1
      straight, near 1 a lane follower, near 0 a circler and a bouncer); laps per 1000
      iterations and the share at full turn beside it (issue 15, motion; docs/model.md D33)
    variant: main
    test: training
    threshold: 0.6
    direction: ">="
    # the hue-blind avoider avoids by construction: it has this claim's ability (avoidance,
    # not its learning, which 1a and the heldout-learning claims test): a reference (D42)
    nulls: [literal, no-colour, random]
    references: [avoider]
  - id: "2"
    group: "2"
    paper: >-
      "... evidence the generalization capacity for navigation in distinct environments."
    statement: >-
      Generalisation: in the unseen transfer rooms, learning off, the trained brain has at most
      50% of the control's collisions per 1000 iterations while it still gets around (it visits
      at least half as many free cells as the control)
    metric: transfer_ratio_covered
    description: >-
      median over seeds of (collisions trained + 1) / (collisions control + 1) in
      ../transfer.yaml; a seed whose trained brain visits fewer than half the control's cells
      (e.g. it circles in a corner) counts at least 1, no better than the control (issue 15,
      motion; docs/model.md D34)
    variant: main
    test: transfer
    threshold: 0.5
    direction: "<="
    # the hue-blind avoider avoids by construction: it has this claim's ability (avoidance,
    # not its learning, which 1a and the heldout-learning claims test): a reference (D42)
    nulls: [literal, random]
    references: [avoider]
  - id: "3a"
    group: "3"
    paper: &paper3 >-
      "The robot needs touching two or three times each target until it reactively seeks them."
    statement: >-
      Reactive target seeking appears after at most 3 contacts with each target: the median
      target's captures before its first sought capture is at most 3, and the seed sought
      nothing before its first contact with a target
    metric: contacts_per_target
    description: >-
      median over seeds of the median over target ids of the captures of that target during
      training before its first sought capture (inf if never sought; inf for a seed whose very
      first capture was already sought: seeking there before any contact did not appear
      through contacts). Sought: from first sight, contact-free, driving straight on would
      have missed the target, the robot turned towards it at least 15 degrees more than its
      habitual turn predicts (issue 15, motion; docs/model.md D35), and the target caused it:
      the same driver replayed from the same state at first sight with that target removed
      does not reach its place within 1.5x the approach's time (issue 15, 3a; D43)
    variant: main
    test: training
    threshold: 3.0
    direction: "<="
    nulls: [no-colour, u-frozen, literal, hue-blind, random, avoider]
  - id: "3b"
    group: "3"
    paper: *paper3
    statement: >-
      After training, learning off, once a target is in view the trained brain takes it at
      least 3x faster than the control (targets world)
    metric: seek_speed
    description: >-
      median over seeds of the control's restricted mean time from a target's first sight to
      its capture over the trained brain's (Kaplan-Meier over the targets seen, uncaptured ones
      censored at the pass's end, to a horizon of 10 sensor ranges of driving; issue 15,
      motion; docs/model.md D36)
    variant: main
    test: targets
    threshold: 3.0
    direction: ">="
    nulls: [no-colour, corridors-only, literal, hue-blind, random, avoider]
  - id: "3b-swapped"
    group: "3"
    paper: *paper3
    statement: >-
      With the hue meanings swapped, once a target is in view the trained brain takes it at
      least 3x faster than the control
    metric: seek_speed
    description: as claim 3b, in the swapped targets world
    variant: swapped
    test: targets
    threshold: 3.0
    direction: ">="
    nulls: [control, hue-blind-swapped, random-swapped, avoider-swapped]
  - id: "4"
    group: "4"
    paper: &paper4 >-
      "... it learns to discriminate distinct classes of objects (attractive and repulsive)";
      no colour is special.
    statement: >-
      Object discrimination by hue alone: among identical discs that differ only in hue, the
      robot approaches those of the attractive hue at least 0.5 more often than those of the
      repulsive hue (P(approach | in view), chance 0)
    metric: hue_contrast
    description: >-
      median over seeds of P(approach | in view, attractive class) - P(approach | in view,
      repulsive class) in hue-only.yaml recoloured with the trained hues (learning off; a disc
      is approached when touched after it was in view; stages with one class only, at the same
      places); a seed that approaches no disc scores 0
    variant: main
    test: hue
    threshold: 0.5
    direction: ">="
    nulls: [control, no-colour, corridors-only, literal, hue-blind, random, avoider]
  - id: "4-inverted"
    group: "4"
    paper: *paper4
    statement: >-
      The discrimination follows the hue: in the same world with the classes' hues exchanged at
      test time, the contrast by class inverts to at most -0.5
    metric: hue_contrast_swapped
    description: >-
      as claim 4, in hue-only.yaml with the two disc classes' hues exchanged (the walls keep
      theirs): P(approach | in view) of the attractive class (now showing the repulsive hue)
      minus that of the repulsive class; a seed that approaches no disc scores 0
    variant: main
    test: hue-swapped
    threshold: -0.5
    direction: "<="
    nulls: [control, no-colour, corridors-only, literal, hue-blind, random, avoider]
  - id: "4-swapped"
    group: "4"
    paper: *paper4
    statement: >-
      With the hue meanings swapped in training (swapped.yaml), discrimination by hue is learned
      to the same threshold (contrast at least 0.5)
    metric: hue_contrast
    description: as claim 4, for the brain trained on swapped.yaml (hue world in its hues)
    variant: swapped
    test: hue
    threshold: 0.5
    direction: ">="
    nulls: [control, hue-blind-swapped, random-swapped, avoider-swapped]
  # one claim per condition of the spatial-angle world (both sides pooled): 5-<condition>
  - id: "5"
    group: "5"
    paper: &paper5 >-
      "The trajectory exhibited at Fig. 7 (b) indicates that the robot behavior prioritises the
      closest object ... (d) ... indicates the preference for the closest object."
    statement: >-
      Spatial discrimination ({stage}): with the far target's image as large as the near
      one's ("equal") or larger ("larger"), the closer target is captured first in at least
      80% of the arrangements (near target left and right)
    metric: nearest_first_angle
    description: >-
      pooled share of a seed's two arrangements (near target left, right) whose first capture
      (learning off) is the target nearest the start, in spatial-angle.yaml, seeds resampled
      with their arrangements; chance beside it: half the share of arrangements with a
      capture; each side's share beside it
    variant: main
    test: angle
    threshold: 0.8
    direction: ">="
    nulls: [control, no-colour, u-frozen, corridors-only, literal, random, avoider]
  # one claim per one-target stage of the spatial world: 5-<stage>
  - id: "5-alone"
    group: "5"
    paper: *paper5
    statement: >-
      Spatial discrimination ({stage}): the far target alone, at the same place, is captured
      in at least 80% of seeds (a choice, not blindness)
    metric: alone_captured
    description: share of seeds capturing the lone target (learning off)
    variant: main
    test: spatial
    threshold: 0.8
    direction: ">="
    nulls: [control, no-colour, u-frozen, corridors-only, literal, random, avoider]
  - id: "6a"
    group: "6"
    paper: &paper6 >-
      "... neuron models with inner dynamics provide the learning of spatial proximity concept,
      which makes possible ... prioritising the attractive closest objects."
    statement: >-
      With the proximity taken out of attraction only (ablation proximity_ar, D28: the brain
      still learns to seek), the closer-first preference of claim 5 falls towards chance
    metric: nearest_first_angle_captured
    description: >-
      share of nearest-first captures among the ablated brain's (seed, arrangement) pairs with
      a capture in spatial-angle.yaml (image size equal or favouring the far target), seeds
      resampled with their arrangements; passes at <= 0.65 (chance 0.5); the share of
      arrangements with a capture is shown beside it
    variant: no-proximity
    test: angle
    threshold: 0.65
    direction: "<="
    nulls: [control, no-colour, random, avoider]
    references: [main]
  - id: "6a-distance"
    group: "6"
    paper: *paper6
    statement: >-
      With only the distance taken out of attraction (ablation proximity_ar: AR takes its
      column's mean u, docs/model.md D28), the closer-first preference falls towards chance,
      i.e. the learned proximity code, not the nearer target's larger image, carries it
    metric: nearest_first_captured_pairs
    description: >-
      share of nearest-first captures among the (seed, arrangement) pairs with a capture,
      ablated brain, seeds resampled with their arrangements; passes at <= 0.65 (chance 0.5)
    variant: no-proximity
    test: spatial
    threshold: 0.65
    direction: "<="
    nulls: [no-colour, corridors-only, random, avoider]
    references: [main]
  - id: "6b"
    group: "6"
    paper: *paper6
    statement: >-
      With CI/AR/RR learning off, the hue discrimination of claim 4 falls towards chance: the
      ablated brain's contrast is at most 0.25 (chance 0), while it still approaches discs
    metric: hue_contrast_ablated
    description: >-
      as claim 4 for the ablated brain; passes at <= 0.25; a seed that approaches no disc
      scores 1 (no loss of discrimination shown), so a brain that circles or touches nothing
      cannot pass
    variant: no-colour
    test: hue
    threshold: 0.25
    direction: "<="
    nulls: [literal, hue-blind, random, avoider]
    references: [main]
  # issue 16: the robot "continuously learns" (learning is never switched off in the paper)
  - id: "L1"
    group: "L"
    paper: &paperL >-
      "As navigation proceeds, the interactions with the environment (contacts with objects)
      occur, providing necessary conditions to the autonomous system continuously learns
      efficient attractive and repulsive behaviors."
    statement: >-
      Lifelong stability: learning on throughout, a fresh brain walking paper.yaml for 300,000
      iterations has at most 2 collisions per 1000 iterations in every tenth after the first
    metric: lifelong_worst_after_first
    description: >-
      median over seeds of the largest collisions per 1000 iterations among tenths 2-10
    variant: lifelong
    test: lifelong
    threshold: 2.0
    direction: "<="
    nulls: [control]
  - id: "L2"
    group: "L"
    paper: *paperL
    statement: >-
      Lifelong avoidance: in the last tenth the learning brain has at most 0.2x the random
      walk's collisions
    metric: lifelong_last_vs_random
    description: >-
      median over seeds of (collisions + 1) / (random walk's collisions + 1) in the last tenth
    variant: lifelong
    test: lifelong
    threshold: 0.2
    direction: "<="
    nulls: [control]
  - id: "L3"
    group: "L"
    paper: *paperL
    statement: >-
      Lifelong seeking kept: in the last tenth the learning brain captures at least 1.5x the
      random walk's targets
    metric: lifelong_captures_vs_random
    description: >-
      median over seeds of (captures + 1) / (random walk's captures + 1) in the last tenth
    variant: lifelong
    test: lifelong
    threshold: 1.5
    direction: ">="
    nulls: [control]
  # issue 15, item 5: held-out worlds and hue pairs (scenarios/reproduce/heldout/, never used
  # to choose anything). Thresholds are those of the main claims (2, 3b, 1a), not tuned here.
  - id: "heldout-avoidance"
    group: "heldout"
    paper: &paperH >-
      "... evidence the generalization capacity for navigation in distinct environments."
    statement: >-
      Held-out geometry: in the held-out worlds' target stages with the shipped hues, learning
      off, the brain trained on the shipped curriculum has at most 50% of the collisions of the
      random walk of the same seed in the same worlds (claim 2's threshold)
    metric: heldout_collision_vs_walk
    description: >-
      median over seeds of (collisions trained + 1) / (collisions random walk + 1), summed over
      the target stages of heldout/shipped-hues.yaml (maze, hall, octagon); the random walk is
      the seed's, run in each of those stages (docs/model.md D44: the untrained control drives
      straight into walls, so anything that turns, the random walk too, halved its collisions;
      the ratio to the control is shown beside)
    variant: main
    test: heldout
    threshold: 0.5
    direction: "<="
    # the hue-blind avoider avoids by construction: it has this claim's ability (avoidance,
    # not its learning, which 1a and the heldout-learning claims test): a reference (D42)
    nulls: [control, literal, random]
    references: [avoider]
  - id: "heldout-seeking"
    group: "heldout"
    paper: *paperH
    statement: >-
      Held-out geometry: in the held-out worlds with the shipped hues, learning off, the trained
      brain takes a target it sees at least 3x as fast as the control (claim 3b's metric and
      threshold)
    metric: heldout_seek_speed
    description: >-
      median over seeds of the control's restricted mean time from a target's first sight to its
      capture / the trained brain's (claim 3b's seek_speed), over the target stages of
      heldout/shipped-hues.yaml
    variant: main
    test: heldout
    threshold: 3.0
    direction: ">="
    nulls: [no-colour, corridors-only, literal, hue-blind, random, avoider]
  - id: "heldout-learning-maze"
    group: "heldout"
    paper: *paperH
    statement: >-
      Learning from scratch in the held-out maze (its own hues): the last training pass has at
      most 25% of the first pass's collisions per 1000 iterations (claim 1a's threshold)
    metric: last_over_first
    description: >-
      median over seeds of (collisions/1000, last pass) / (collisions/1000, first pass) of
      heldout/maze.yaml (first and last pass: the explore world, no targets)
    variant: scratch-maze
    test: training
    threshold: 0.25
    direction: "<="
    nulls: [scratch-maze-literal]
  - id: "heldout-avoidance-maze"
    group: "heldout"
    paper: *paperH
    statement: >-
      Learning from scratch in the held-out maze: then, learning off, its target stage has at
      most 50% of the collisions of the random walk of the same seed there (claim 2's threshold)
    metric: heldout_collision_vs_walk
    description: >-
      median over seeds of (collisions trained + 1) / (collisions random walk + 1) in
      heldout/maze-targets.yaml (the seed's random walk in that stage, docs/model.md D44; the
      ratio to the untrained control, the same seed's initial brain, is shown beside)
    variant: scratch-maze
    test: heldout
    threshold: 0.5
    direction: "<="
    # the untrained control lacks avoidance by construction (innate reflexes only): a null.
    # The literal preset learning maze is not: it is the paper's own learning rule at the
    # paper's values, which may learn some avoidance (octagon, tuning seeds 0-9: first-to-last
    # 0.52), so a pass would be a finding about the paper, not a broken metric: shown beside
    # as a comparison (a reference: no null warning), docs/model.md D44
    nulls: [control]
    references: [scratch-maze-literal]
  - id: "heldout-seeking-maze"
    group: "heldout"
    paper: *paperH
    statement: >-
      Learning from scratch in the held-out maze: then, learning off, its capture rate is at
      least 3x the control's (claim 3b's threshold)
    metric: heldout_seek_speed
    description: >-
      median over seeds of the control's restricted mean time from a target's first sight to its
      capture / the trained brain's (claim 3b's seek_speed), in heldout/maze-targets.yaml
    variant: scratch-maze
    test: heldout
    threshold: 3.0
    direction: ">="
    nulls: [scratch-maze-literal]
  - id: "heldout-learning-hall"
    group: "heldout"
    paper: *paperH
    statement: >-
      Learning from scratch in the held-out hall (its own hues): the last training pass has at
      most 25% of the first pass's collisions per 1000 iterations (claim 1a's threshold)
    metric: last_over_first
    description: >-
      median over seeds of (collisions/1000, last pass) / (collisions/1000, first pass) of
      heldout/hall.yaml (first and last pass: the explore world, no targets)
    variant: scratch-hall
    test: training
    threshold: 0.25
    direction: "<="
    nulls: [scratch-hall-literal]
  - id: "heldout-avoidance-hall"
    group: "heldout"
    paper: *paperH
    statement: >-
      Learning from scratch in the held-out hall: then, learning off, its target stage has at
      most 50% of the collisions of the random walk of the same seed there (claim 2's threshold)
    metric: heldout_collision_vs_walk
    description: >-
      median over seeds of (collisions trained + 1) / (collisions random walk + 1) in
      heldout/hall-targets.yaml (the seed's random walk in that stage, docs/model.md D44; the
      ratio to the untrained control, the same seed's initial brain, is shown beside)
    variant: scratch-hall
    test: heldout
    threshold: 0.5
    direction: "<="
    # the untrained control lacks avoidance by construction (innate reflexes only): a null.
    # The literal preset learning hall is not: it is the paper's own learning rule at the
    # paper's values, which may learn some avoidance (octagon, tuning seeds 0-9: first-to-last
    # 0.52), so a pass would be a finding about the paper, not a broken metric: shown beside
    # as a comparison (a reference: no null warning), docs/model.md D44
    nulls: [control]
    references: [scratch-hall-literal]
  - id: "heldout-seeking-hall"
    group: "heldout"
    paper: *paperH
    statement: >-
      Learning from scratch in the held-out hall: then, learning off, its capture rate is at
      least 3x the control's (claim 3b's threshold)
    metric: heldout_seek_speed
    description: >-
      median over seeds of the control's restricted mean time from a target's first sight to its
      capture / the trained brain's (claim 3b's seek_speed), in heldout/hall-targets.yaml
    variant: scratch-hall
    test: heldout
    threshold: 3.0
    direction: ">="
    nulls: [scratch-hall-literal]
  - id: "heldout-learning-octagon"
    group: "heldout"
    paper: *paperH
    statement: >-
      Learning from scratch in the held-out octagon (its own hues): the last training pass has at
      most 25% of the first pass's collisions per 1000 iterations (claim 1a's threshold)
    metric: last_over_first
    description: >-
      median over seeds of (collisions/1000, last pass) / (collisions/1000, first pass) of
      heldout/octagon.yaml (first and last pass: the explore world, no targets)
    variant: scratch-octagon
    test: training
    threshold: 0.25
    direction: "<="
    nulls: [scratch-octagon-literal]
  - id: "heldout-avoidance-octagon"
    group: "heldout"
    paper: *paperH
    statement: >-
      Learning from scratch in the held-out octagon: then, learning off, its target stage has at
      most 50% of the collisions of the random walk of the same seed there (claim 2's threshold)
    metric: heldout_collision_vs_walk
    description: >-
      median over seeds of (collisions trained + 1) / (collisions random walk + 1) in
      heldout/octagon-targets.yaml (the seed's random walk in that stage, docs/model.md D44; the
      ratio to the untrained control, the same seed's initial brain, is shown beside)
    variant: scratch-octagon
    test: heldout
    threshold: 0.5
    direction: "<="
    # the untrained control lacks avoidance by construction (innate reflexes only): a null.
    # The literal preset learning octagon is not: it is the paper's own learning rule at the
    # paper's values, which may learn some avoidance (octagon, tuning seeds 0-9: first-to-last
    # 0.52), so a pass would be a finding about the paper, not a broken metric: shown beside
    # as a comparison (a reference: no null warning), docs/model.md D44
    nulls: [control]
    references: [scratch-octagon-literal]
  - id: "heldout-seeking-octagon"
    group: "heldout"
    paper: *paperH
    statement: >-
      Learning from scratch in the held-out octagon: then, learning off, its capture rate is at
      least 3x the control's (claim 3b's threshold)
    metric: heldout_seek_speed
    description: >-
      median over seeds of the control's restricted mean time from a target's first sight to its
      capture / the trained brain's (claim 3b's seek_speed), in heldout/octagon-targets.yaml
    variant: scratch-octagon
    test: heldout
    threshold: 3.0
    direction: ">="
    nulls: [scratch-octagon-literal]
