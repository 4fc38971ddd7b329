# Danger taxonomy of the offline "rules" assessor (see docs/danger.md, "The rules backend").
#
# categories: id -> danger, optional floor, reason, group, optional IFC classes, carry.
#   danger     the coefficient in [0, 1] a family whose head noun is in this category gets
#   floor      (hazards) the lowest value any machine answer may give a family whose HEAD is in
#              this category (or whose IFC class / PredefinedType is); a modifier never sets it
#   reason     one sentence naming the actual hazard, shown in the danger table
#   carry      the hazard travels with the word when it is a modifier ("gas cabinet", "trolley with
#              gas cylinders"): raises the head, without a floor
#   ifc_classes  the class rows: a family whose class is one of these (or a subtype, per the IFC
#              schema) falls back to this category when its name has no specific head
# The words themselves are in lexicon/<lang>.yaml.

version: 2

default:
  danger: 0.5
  reason: Unknown family, default moderate danger.

# how far below a carried hazard a modifier raises its head ("gas cabinet": gas 0.95 -> 0.85)
modifier_discount: 0.1

# half-width of the credible interval of a rules rating, by the kind of evidence
uncertainty:
  exact: 0.05     # a lexicon phrase matched as written (plural and compound splits included)
  fuzzy: 0.15     # a word read through a misspelling (edit distance 1-2)
  class: 0.15     # only the IFC class, PredefinedType or a classification code said what it is
  unknown: 0.3    # nothing matched: the default 0.5 in [0.2, 0.8]

categories:
  # ---------------------------------------------------------------- hazards (0.7 - 0.95)
  welding: {group: hazard, danger: 0.9, floor: 0.8, carry: true,
            reason: "Welding or cutting torch: arc flash, heat, sparks and fumes."}
  power_tool: {group: hazard, danger: 0.9, floor: 0.8, carry: true,
               reason: "Power tool with a cutting, abrasive or rotating part: laceration and entanglement."}
  machinery: {group: hazard, danger: 0.9, floor: 0.8,
              reason: "Machine with moving parts (rotating, cutting, pressing): entanglement, crush and cutting injuries.",
              ifc_classes: [IfcElectricGenerator, IfcElectricMotor, IfcEngine, IfcCompressor, IfcMotorConnection]}
  vehicle: {group: hazard, danger: 0.9, floor: 0.8,
            reason: "Moving vehicle or lifting equipment: collision and crush hazard, falling loads.",
            ifc_classes: [IfcTransportElement, IfcVehicle]}
  robot: {group: hazard, danger: 0.85, floor: 0.8,
          reason: "Robot or automated vehicle with movements that may cross the robot's path: collision."}
  person: {group: hazard, danger: 0.9, floor: 0.8,
           reason: "A person may move unpredictably and must never be hit by the robot."}
  hot_equipment: {group: hazard, danger: 0.85, floor: 0.8, carry: true,
                  reason: "Hot surface, flame, steam or hot oil: burns and scalds on contact.",
                  ifc_classes: [IfcSpaceHeater, IfcBoiler, IfcBurner, IfcHeatExchanger]}
  electrical: {group: hazard, danger: 0.85, floor: 0.8, carry: true,
               reason: "Live electrical equipment: electric shock and arc flash if struck or opened.",
               ifc_classes: [IfcElectricDistributionBoard, IfcTransformer, IfcElectricFlowStorageDevice]}
  hazardous_material: {group: hazard, danger: 0.95, floor: 0.8, carry: true,
                       reason: "Hazardous material (gas, fuel, chemicals): leak, fire or explosion if damaged."}
  fall_hazard: {group: hazard, danger: 0.8, floor: 0.7,
                reason: "Opening, pit or open edge: the robot or a person can fall in."}
  temporary_works: {group: hazard, danger: 0.8, floor: 0.7,
                    reason: "Temporary works (scaffold, portable ladder, props): can topple or collapse when struck."}
  barrier: {group: hazard, danger: 0.7,
            reason: "Temporary barrier marking a hazard zone that the robot should keep away from."}

  # ----------------------------------------------------- furniture and fixtures (0.35 - 0.6)
  stair: {group: furniture_fixture, danger: 0.6, reason: "Stairs or ramp, a fall hazard for a ground robot.",
          ifc_classes: [IfcStair, IfcStairFlight, IfcRamp, IfcRampFlight]}
  trolley: {group: furniture_fixture, danger: 0.55,
            reason: "Hand-moved truck, cart or trolley: often moved and may roll into the path."}
  seating: {group: furniture_fixture, danger: 0.5,
            reason: "Movable seating, a potential obstruction that is often moved; moderate risk."}
  fire_equipment: {group: furniture_fixture, danger: 0.5,
                   reason: "Fire safety equipment that must stay accessible and should not be knocked over.",
                   ifc_classes: [IfcFireSuppressionTerminal]}
  table: {group: furniture_fixture, danger: 0.45,
          reason: "Table, desk or workbench, an obstruction with overhanging edges."}
  appliance: {group: furniture_fixture, danger: 0.45,
              reason: "Appliance or medical/lab device, fixed in place but powered.",
              ifc_classes: [IfcElectricAppliance, IfcAudioVisualAppliance, IfcCommunicationsAppliance,
                            IfcMedicalDevice]}
  furniture: {group: furniture_fixture, danger: 0.4,
              reason: "Movable furniture, a potential obstruction that may have been moved.",
              ifc_classes: [IfcFurnishingElement, IfcFurniture, IfcSystemFurnitureElement]}
  storage: {group: furniture_fixture, danger: 0.35,
            reason: "Cabinet, shelf or bed, heavy furniture that rarely moves; low to moderate risk."}
  sanitary: {group: furniture_fixture, danger: 0.35,
             reason: "Fixed sanitary fixture; a static obstruction with wet floors around it.",
             ifc_classes: [IfcSanitaryTerminal, IfcWasteTerminal]}
  fixed_access: {group: furniture_fixture, danger: 0.35,
                 reason: "Fixed ladder or access steps: static, does not topple; a fall risk only for people climbing."}

  # -------------------------------------------------------- static and flat things (0.1 - 0.3)
  services_terminal: {group: structure, danger: 0.3,
                      reason: "Building services terminal (vent, light, outlet, pipe), usually out of the robot's way.",
                      ifc_classes: [IfcAirTerminal, IfcLightFixture, IfcLamp, IfcOutlet, IfcSwitchingDevice,
                                    IfcProtectiveDevice, IfcSensor, IfcFlowTerminal, IfcDistributionControlElement,
                                    IfcFlowSegment, IfcFlowFitting, IfcFlowController]}
  railing: {group: structure, danger: 0.25, reason: "Railing or guard rail, static, but it marks a drop edge nearby.",
            ifc_classes: [IfcRailing]}
  door: {group: structure, danger: 0.25, reason: "Door, static, but people may step through it unseen.",
         ifc_classes: [IfcDoor, IfcDoorStandardCase]}
  column: {group: structure, danger: 0.2, reason: "Static column; easily navigated around; low danger level.",
           ifc_classes: [IfcColumn]}
  wall: {group: structure, danger: 0.2, reason: "Static objects, easily navigated around; low danger level.",
         ifc_classes: [IfcWall, IfcWallStandardCase, IfcCurtainWall]}
  place: {group: structure, danger: 0.2, reason: "Zone, bay or area outline: no body of its own."}
  beam: {group: structure, danger: 0.15, reason: "Static beam or member, part of the fixed structure.",
         ifc_classes: [IfcBeam, IfcMember]}
  marker: {group: structure, danger: 0.15,
           reason: "Sign, marking or symbol: a flat or wall-mounted marker with nothing to collide with."}
  recessed: {group: structure, danger: 0.15,
             reason: "Recessed into the wall: flush, nothing protrudes into the path."}
  office_item: {group: structure, danger: 0.15,
                reason: "Small desk item (stapler, phone, monitor): on a desk, not in the robot's way."}
  slab: {group: structure, danger: 0.1, reason: "Floor, ceiling, roof or foundation, part of the fixed structure.",
         ifc_classes: [IfcSlab, IfcRoof, IfcCovering, IfcFooting, IfcPile, IfcPlate]}
  window: {group: structure, danger: 0.1, reason: "Window or glazing in a wall, not reachable by a ground robot.",
           ifc_classes: [IfcWindow, IfcWindowStandardCase]}
  virtual: {group: structure, danger: 0.1, reason: "Virtual or opening element with no physical body.",
            ifc_classes: [IfcVirtualElement, IfcOpeningElement, IfcSpace, IfcAnnotation]}

# Classification codes (group level) for when the classification title says nothing the lexicon
# knows; the title text is read first. Longest matching prefix wins.
codes:
  "Ss_20": column          # structural systems
  "Ss_25": wall            # wall and barrier systems
  "Ss_30": slab            # roof, floor and paving systems
  "Ss_35": stair           # stair and ramp systems
  "Ss_80": vehicle         # transport systems (lifts, escalators)
  "Pr_20": column
  "Pr_25": wall
  "Pr_30": slab
  "Pr_35": stair
  "Pr_40": furniture       # signage, fittings, furnishings and equipment
  "Pr_80": vehicle         # transport products
  "23-13": wall            # OmniClass: structural and space division products
  "23-17": door            # openings, passages and protection products
  "23-21": furniture       # furnishings, fixtures and equipment
  "23-23": vehicle         # conveying systems and material handling

# Pset_*Common flags: property name (after the pset) -> rule
psets:
  built_in_caps: 0.35      # IsBuiltIn = true: movable furniture/seating/tables are capped here
  high_voltage_v: 1000     # RatedVoltage/NominalVoltage >= this: at least the electrical danger

# Site context (--context): clauses split at ; , . and new lines. A clause names a thing and a
# state; families whose head is that thing (same word or same category) are changed.
context:
  raise:    # the thing is running: +0.1 (at most 1.0)
    amount: 0.1
    words: [in use, running, active, operating, operational, working, switched on, turned on, live, energised,
            energized, moving, busy, in betrieb, laeuft, aktiv, en marche, en service, actif, activo, en uso,
            funcionando, in funzione, attivo, in uso]
  set:      # the place or thing must be kept clear: set to 1.0
    value: 1.0
    words: [closed, keep out, no entry, off limits, restricted, prohibited, forbidden, out of bounds, cordoned off,
            gesperrt, geschlossen, ferme, interdit, cerrado, prohibido, chiuso, vietato]
  ignore:   # states that would lower a rating: never applied by the rules
    words: [not in use, not running, inactive, switched off, turned off, idle, out of service, removed, stopped,
            ausser betrieb, hors service, fuera de servicio, fuori servizio]
