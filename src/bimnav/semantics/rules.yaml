# Danger taxonomy for the offline "rules" assessor (see docs/danger.md).
#
# Each category has
#   danger    the coefficient in [0, 1] the rules give a family of this category
#   floor     (optional) the lowest value any backend answer may give such a family
#   reason    one sentence shown in the danger table
#   keywords  terms searched in the family's key, names, descriptions and name-like properties.
#             Text is folded first: lower case, umlauts to ae/oe/ue, ss for sharp s, accents
#             dropped, CamelCase and _-:/.() split into words. A plain term must match whole
#             words (an English plural s/es is allowed); '*' stands for any letters, which is
#             how German compounds are caught ('*wand' matches Innenwand, Aussenwand).
#   exclude   (optional) phrases removed from the text before this category's keywords are
#             tried ('mixer tap' is a faucet, not a concrete mixer)
#   ifc_classes  IFC entity names; a family whose class is one of these or a subtype of one
#             (per the IFC schema) matches the category
#
# A family may match several categories; the most dangerous one wins, so words added to a name
# can raise a rating but never lower it.

version: 1

default:
  danger: 0.5
  reason: Unknown family, default moderate danger.

categories:
  # ---------------------------------------------------------------- hazards (0.8 - 1.0)
  - id: power_tool
    group: hazard
    danger: 0.9
    floor: 0.8
    reason: Power tool with cutting or rotating parts that can cause serious injury and damage.
    keywords: [grinder, angle grinder, saw, circular saw, chainsaw, chain saw, table saw,
      drill, hammer drill, jackhammer, jack hammer, breaker, nail gun, nailer, welder, welding,
      cutter, power tool, flex, "schleif*", "*schleifer", "*schleifmaschine", "*saege",
      "saege*", bohrmaschine, bohrhammer, "*bohrer", stemmhammer, presslufthammer,
      "schweiss*", trennschleifer, winkelschleifer, werkzeug, elektrowerkzeug]
    exclude: [flex duct, flex pipe, flex hose, flexrohr, flexschlauch]

  - id: machinery
    group: hazard
    danger: 0.9
    floor: 0.8
    reason: Heavy machinery with moving parts; contact can cause serious harm.
    keywords: [machine, machinery, concrete mixer, cement mixer, mortar mixer, mixer,
      compressor, generator, conveyor, crusher, hydraulic press, lathe, milling machine,
      "maschine*", "*maschine", "*mischer", mischer, kompressor, stromaggregat, aggregat,
      foerderband, presse, motor, engine, turbine]
    exclude: [mixer tap, tap mixer, washing machine, vending machine, coffee machine,
      dishwashing machine, sewing machine, waschmaschine, spuelmaschine, geschirrspuelmaschine,
      kaffeemaschine, nahmaschine, naehmaschine]
    ifc_classes: [IfcElectricGenerator, IfcElectricMotor, IfcEngine, IfcCompressor,
      IfcMotorConnection]

  - id: vehicle
    group: hazard
    danger: 0.9
    floor: 0.8
    reason: Moving vehicle or lifting equipment that can collide with or crush the robot.
    keywords: [forklift, fork lift, lift truck, stapler, gabelstapler, "*stapler", truck,
      lorry, excavator, digger, bulldozer, loader, dumper, crane, tower crane, vehicle, car,
      van, tractor, pallet jack, pallet truck, scissor lift, boom lift, aerial work platform,
      cherry picker, hoist, lift, elevator, escalator, aufzug, fahrstuhl, rolltreppe, bagger,
      radlader, kran, "*kran", fahrzeug, lkw, pkw, hubwagen, hebebuehne, "*hebebuehne",
      hubarbeitsbuehne]
    exclude: [lift door, lift shaft wall]
    ifc_classes: [IfcTransportElement, IfcVehicle]

  - id: robot
    group: hazard
    danger: 0.85
    floor: 0.8
    reason: Dynamic object with unpredictable movements that may cross the robot's path.
    keywords: [robot, robots, robotic, other robot, agv, amr, automated guided vehicle,
      mobile robot, drone, roboter, "*roboter", cobot, manipulator, robot arm]

  - id: person
    group: hazard
    danger: 0.9
    floor: 0.8
    reason: A person may move unpredictably and must never be hit by the robot.
    keywords: [person, people, human, humans, worker, workers, man, men, woman, women,
      pedestrian, crowd, visitor, mensch, mann, frau, menschen, personen, arbeiter, mitarbeiter,
      fussgaenger]

  - id: hot_equipment
    group: hazard
    danger: 0.85
    floor: 0.8
    reason: Hot equipment that can burn people or damage the robot on contact.
    keywords: [heater, space heater, radiator, boiler, furnace, stove, oven, cooker, hob,
      fireplace, burner, hot, hot water tank, heat pump, heizkoerper, "heiz*", heizung,
      kessel, "*kessel", ofen, "*ofen", herd, "*herd", "herd*", kamin, brenner, waermepumpe,
      "*radiator"]
    ifc_classes: [IfcSpaceHeater, IfcBoiler, IfcBurner, IfcHeatExchanger]

  - id: electrical
    group: hazard
    danger: 0.85
    floor: 0.8
    reason: Electrical equipment with a risk of shock or arc flash if struck.
    keywords: [electrical panel, electric panel, distribution board, switchboard, switchgear,
      transformer, substation, high voltage, live cable, power cable, electrical cabinet,
      breaker panel, fuse box, battery, charger, charging station, schaltschrank,
      verteiler, stromverteiler, unterverteilung, "*verteilung", hauptverteilung,
      trafo, transformator, hochspannung, starkstrom, sicherungskasten, ladestation,
      elektroverteiler, elektroschrank]
    ifc_classes: [IfcElectricDistributionBoard, IfcTransformer, IfcElectricFlowStorageDevice]

  - id: hazardous_material
    group: hazard
    danger: 0.95
    floor: 0.8
    reason: Hazardous material (gas, fuel or chemicals) that can leak, burn or explode if damaged.
    keywords: [gas, gas cylinder, gas bottle, propane, butane, acetylene, oxygen cylinder,
      chemical, chemicals, fuel, fuel tank, diesel, petrol, gasoline, solvent, acid, paint store,
      flammable, explosive, explosives, hazardous, hazmat, gasflasche, "gas*flasche",
      gastank, gasleitung, chemikalie, chemikalien, gefahrstoff, gefahrstoffe, kraftstoff,
      benzin, loesungsmittel, saeure, brennbar, explosiv, sprengstoff]

  - id: fall_hazard
    group: hazard
    danger: 0.8
    reason: Open edge, pit or excavation where the robot could fall or get stuck.
    keywords: [floor hole, hole in floor, floor opening, open edge, shaft, pit, trench, excavation,
      manhole, loch, deckenoeffnung, absturzkante, graben, baugrube, grube, schacht]

  - id: temporary_works
    group: hazard
    danger: 0.8
    reason: Temporary works that can topple or collapse onto people when struck.
    keywords: [scaffold, scaffolding, scaffold tower, mobile tower, ladder, step ladder,
      stepladder, trestle, formwork, shoring, falsework, prop, props, geruest, "*geruest",
      baugeruest, leiter, stehleiter, "*leiter", schalung, abstuetzung, bock]

  - id: barrier
    group: hazard
    danger: 0.7
    reason: Temporary barrier marking a hazard zone that the robot should keep away from.
    keywords: [barrier, temporary barrier, barricade, safety fence, temporary fence, fence,
      hoarding, cone, traffic cone, pylon, warning tape, exclusion zone, absperrung,
      "*absperrung", absperrgitter, bauzaun, zaun, "*zaun", barriere, leitkegel, pylone,
      warnbake, baustelle, construction site]

  # ----------------------------------------------------- furniture and fixtures (0.3 - 0.6)
  - id: stair
    group: furniture_fixture
    danger: 0.6
    reason: Stairs or ramp, a fall hazard for a ground robot.
    keywords: [stair, stairs, staircase, stairway, ramp, steps, step, treppe, "*treppe",
      treppen, "*treppen", rampe, stufe, stufen, treppenlauf]
    ifc_classes: [IfcStair, IfcStairFlight, IfcRamp, IfcRampFlight]

  - id: trolley
    group: furniture_fixture
    danger: 0.55
    reason: Wheeled cart or trolley that is often moved and may roll into the path.
    keywords: [trolley, cart, hand truck, wheelbarrow, dolly, rollwagen, "*wagen",
      schubkarre, sackkarre, transportwagen]

  - id: seating
    group: furniture_fixture
    danger: 0.5
    reason: Movable seating, a potential obstruction that is often moved; moderate risk.
    keywords: [chair, chairs, stool, armchair, seat, seats, seating, sofa, couch, bench,
      recliner, ottoman, stuhl, "*stuhl", stuehle, "*stuehle", hocker, sessel, "*sessel",
      sitzbank, "*sofa", "*couch", sitz, "*sitz"]

  - id: fire_equipment
    group: furniture_fixture
    danger: 0.5
    reason: Fire safety equipment that must stay accessible and should not be knocked over.
    keywords: [fire extinguisher, extinguisher, fire hose, hose reel, hydrant, fire alarm,
      feuerloescher, loescher, hydrant, brandschutz, wandhydrant]
    ifc_classes: [IfcFireSuppressionTerminal]

  - id: table
    group: furniture_fixture
    danger: 0.45
    reason: Movable table or desk, a potential obstruction with overhanging edges.
    keywords: [table, tables, desk, desks, workbench, work bench, counter, countertop,
      counter top, tisch, tische, "*tisch", "*tische", schreibtisch, werkbank, theke,
      arbeitsplatte]
    exclude: [elektrisch, statisch, praktisch, automatisch, hydraulisch, akustisch,
      kritisch, technisch, elektrotechnisch, haustechnisch]

  - id: appliance
    group: furniture_fixture
    danger: 0.45
    reason: Household or office appliance, fixed in place but electrically powered.
    keywords: [appliance, fridge, refrigerator, freezer, dishwasher, washing machine, dryer,
      microwave, printer, copier, vending machine, coffee machine, television, tv,
      kuehlschrank, gefrierschrank, "*spuelmaschine", waschmaschine, trockner, mikrowelle,
      drucker, kopierer, kaffeemaschine, fernseher]
    ifc_classes: [IfcElectricAppliance, IfcAudioVisualAppliance, IfcCommunicationsAppliance,
      IfcMedicalDevice]

  - id: furniture
    group: furniture_fixture
    danger: 0.4
    reason: Movable furniture, a potential obstruction that may have been moved.
    keywords: [furniture, furnishing, furnishings, piano, plant, plants, planter, pot,
      moebel, "*moebel", einrichtung, klavier, pflanze, "*pflanze", blumenkuebel]
    ifc_classes: [IfcFurnishingElement, IfcFurniture, IfcSystemFurnitureElement]

  - id: storage
    group: furniture_fixture
    danger: 0.35
    reason: Cabinet, shelf or bed, heavy furniture that rarely moves; low to moderate risk.
    keywords: [cabinet, cupboard, shelf, shelves, shelving, bookcase, bookshelf, wardrobe,
      closet, drawer, drawers, dresser, locker, rack, storage, bed, beds, bunk, schrank,
      "*schrank", schraenke, regal, "*regal", kommode, spind, bett, "*bett", betten]

  - id: sanitary
    group: furniture_fixture
    danger: 0.35
    reason: Fixed sanitary fixture; a static obstruction with wet floors around it.
    keywords: [sink, basin, washbasin, wash basin, toilet, wc, urinal, shower, bathtub,
      bath tub, bath, tub, vanity, faucet, tap, mixer tap, bidet, waschbecken, "*becken",
      spuele, "*spuele", toilette, klosett, urinal, dusche, "*dusche", badewanne, wanne,
      armatur, waschtisch]
    ifc_classes: [IfcSanitaryTerminal, IfcWasteTerminal]

  - id: services_terminal
    group: furniture_fixture
    danger: 0.3
    reason: Building services terminal (vent, light, outlet), usually out of the robot's way.
    keywords: [air terminal, diffuser, grille, vent, ventilation, duct, light, lamp,
      luminaire, outlet, socket, switch, sensor, thermostat, zuluft, abluft, luftauslass,
      lueftung, "*lueftung", leuchte, "*leuchte", lampe, "*lampe", steckdose, schalter]
    ifc_classes: [IfcAirTerminal, IfcLightFixture, IfcLamp, IfcOutlet, IfcSwitchingDevice,
      IfcProtectiveDevice, IfcSensor, IfcFlowTerminal, IfcDistributionControlElement, IfcFlowSegment,
      IfcFlowFitting, IfcFlowController]

  # -------------------------------------------------------- static structure (0.1 - 0.25)
  - id: railing
    group: structure
    danger: 0.25
    reason: Railing or handrail, static, but it marks a drop edge nearby.
    keywords: [railing, railings, handrail, guardrail, balustrade, gelaender, "*gelaender",
      handlauf, bruestung]
    ifc_classes: [IfcRailing]

  - id: door
    group: structure
    danger: 0.25
    reason: Door, static, but people may step through it unseen.
    keywords: [door, doors, doorway, door frame, gate, tuer, "*tuer", tueren, "*tueren", tor,
      garagentor, rolltor, schiebetor, zarge, tuerzarge]
    ifc_classes: [IfcDoor, IfcDoorStandardCase]

  - id: column
    group: structure
    danger: 0.2
    reason: Static column; easily navigated around; low danger level.
    keywords: [column, columns, pillar, pier, post, stuetze, "*stuetze", saeule, "*saeule",
      pfeiler, pfosten]
    ifc_classes: [IfcColumn]

  - id: wall
    group: structure
    danger: 0.2
    reason: Static objects, easily navigated around; low danger level.
    keywords: [wall, walls, "*wall", partition, basic wall, curtain wall, wand, "*wand",
      waende, "*waende", mauer, "*mauer", trennwand, innenwand, aussenwand]
    ifc_classes: [IfcWall, IfcWallStandardCase, IfcCurtainWall]

  - id: beam
    group: structure
    danger: 0.15
    reason: Static beam or member, part of the fixed structure.
    keywords: [beam, beams, member, rafter, rafters, purlin, joist, truss, girder, lintel,
      wide flange, mullion, traeger, "*traeger", sparren, pfette, unterzug, balken,
      "*balken", sturz]
    ifc_classes: [IfcBeam, IfcMember]

  - id: slab
    group: structure
    danger: 0.1
    reason: Floor, ceiling, roof or foundation, part of the fixed structure.
    keywords: [slab, floor, ceiling, roof, foundation, footing, plinth, covering, decke,
      "*decke", boden, "*boden", bodenplatte, "*platte", dach, "*dach", fundament,
      "*fundament", estrich]
    ifc_classes: [IfcSlab, IfcRoof, IfcCovering, IfcFooting, IfcPile, IfcPlate]

  - id: window
    group: structure
    danger: 0.1
    reason: Window or glazing in a wall, not reachable by a ground robot.
    keywords: [window, windows, skylight, glazing, glazed, pane, fenster, "*fenster",
      verglasung, oberlicht]
    ifc_classes: [IfcWindow, IfcWindowStandardCase]

  - id: virtual
    group: structure
    danger: 0.1
    reason: Virtual or opening element with no physical body.
    ifc_classes: [IfcVirtualElement, IfcOpeningElement, IfcSpace]
