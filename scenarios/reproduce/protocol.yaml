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
  confirmation: "100:140"
  retired: []  # earlier confirmation sets ("START:STOP"): the confirmation may not reuse them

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
  targets: 2

variants:
  main:
    label: "{preset} preset"
    train: [../corridors.yaml, ../targets.yaml]
    tests: {transfer: ../transfer.yaml, targets: ../targets.yaml, spatial: ../spatial.yaml,
            hue: hue-only.yaml, hue-swapped: hue-only.yaml, angle: spatial-angle.yaml}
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
            hue: hue-only.yaml, hue-swapped: hue-only.yaml, angle: spatial-angle.yaml}
    recolour:  # the hue / angle test worlds take the trained hues (issue 15, hue)
      hue: {from: ../targets.yaml}
      hue-swapped: {from: ../targets.yaml, swap: true}
      angle: {from: ../targets.yaml}
  corridors-only:
    label: "null: trained on the corridors only (never touched a target)"
    train: [../corridors.yaml]
    tests: {targets: ../targets.yaml, spatial: ../spatial.yaml,
            hue: hue-only.yaml, hue-swapped: hue-only.yaml, angle: spatial-angle.yaml}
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
            hue: hue-only.yaml, hue-swapped: hue-only.yaml, angle: spatial-angle.yaml}
    recolour:  # the hue / angle test worlds take the trained hues (issue 15, hue)
      hue: {from: ../targets.yaml}
      hue-swapped: {from: ../targets.yaml, swap: true}
      angle: {from: ../targets.yaml}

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
    nulls: [literal]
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
    nulls: [literal]
  - id: "1c"
    group: "1"
    paper: *paper1
    statement: >-
      The robot keeps travelling through the corridors (no circling in place): the last pass
      visits at least half as large a share of the free area as the first pass
    metric: coverage_ratio
    description: >-
      median over seeds of coverage(last pass) / coverage(first pass), coverage =
      cells_visited / free cells (cells one robot diameter wide)
    variant: main
    test: training
    threshold: 0.5
    direction: ">="
    nulls: [literal]
  - id: "2"
    group: "2"
    paper: >-
      "... evidence the generalization capacity for navigation in distinct environments."
    statement: >-
      Generalisation: in the unseen transfer rooms, learning off, the trained brain has at most
      50% of the control's collisions per 1000 iterations
    metric: transfer_ratio
    description: >-
      median over seeds of (collisions trained + 1) / (collisions control + 1) in ../transfer.yaml
    variant: main
    test: transfer
    threshold: 0.5
    direction: "<="
    nulls: [literal]
  - id: "3a"
    group: "3"
    paper: &paper3 >-
      "The robot needs touching two or three times each target until it reactively seeks them."
    statement: Reactive target seeking appears after at most 3 attractive contacts
    metric: contacts_before_seeking
    description: >-
      median over seeds of the attractive contacts during training before the first reactive
      capture
    variant: main
    test: training
    threshold: 3.0
    direction: "<="
    nulls: [no-colour, u-frozen, literal]
  - id: "3b"
    group: "3"
    paper: *paper3
    statement: >-
      After training, learning off, captures per 1000 iterations are at least 3x the control's
      (targets world)
    metric: capture_ratio
    description: >-
      median over seeds of [(captures + 1) per iteration with a target left] trained / the same
      for the control
    variant: main
    test: targets
    threshold: 3.0
    direction: ">="
    nulls: [no-colour, corridors-only, literal]
  - id: "3b-swapped"
    group: "3"
    paper: *paper3
    statement: >-
      With the hue meanings swapped, captures per 1000 iterations are at least 3x the control's
    metric: capture_ratio
    description: as claim 3b, in the swapped targets world
    variant: swapped
    test: targets
    threshold: 3.0
    direction: ">="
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
    nulls: [control, no-colour, corridors-only, literal]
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
    nulls: [control, no-colour, corridors-only, literal]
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
    nulls: [control, no-colour, u-frozen, corridors-only, literal]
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
    nulls: [control, no-colour, u-frozen, corridors-only, literal]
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
    nulls: [control, no-colour]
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
    nulls: [no-colour, corridors-only]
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
    nulls: [literal]
    references: [main]
