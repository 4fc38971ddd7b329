# English lexicon of the rules assessor. Head rule: the LAST noun of the first noun phrase
# ("floor scrubber" is a scrubber, "pedestrian barrier" a barrier, "forklift parking sign" a sign).
lang: en
head: last

terms:
  welding: [welder, welders, welding, welding machine, welding set, welding plant, mig welder, tig welder,
    arc welder, spot welder, stud welder, welding torch, cutting torch, oxy acetylene torch, plasma cutter,
    welding bay, welding station, brazing torch, soldering station, blowtorch, blow torch]
  power_tool: [grinder, grinding, grinding station, cutting, angle grinder, bench grinder, disc cutter, cut off saw, saw, circular saw, chainsaw,
    chain saw, table saw, bandsaw, band saw, mitre saw, miter saw, chop saw, jigsaw, reciprocating saw,
    panel saw, radial arm saw, drill, hammer drill, pillar drill, drill press, core drill, jackhammer,
    jack hammer, breaker, pneumatic breaker, nail gun, nailer, nail gun, power tool, power tools, router,
    planer, thicknesser, wall chaser, chaser, chasing machine, post driver, pile driver, impact wrench,
    sander, belt sander, floor sander, tile cutter, angle grinders, rotary hammer, demolition hammer,
    concrete saw, floor saw, wood chipper, chipper, shredder, spindle moulder, spindle molder, mortiser]
  machinery: [machine, machinery, cnc, cnc machine, machining centre, machining center, lathe, cnc lathe,
    milling machine, mill, press, hydraulic press, press brake, power press, punch press, guillotine,
    shear, shears, concrete mixer, cement mixer, mortar mixer, mixer, compressor, air compressor, generator,
    genset, conveyor, conveyor belt, crusher, compactor, plate compactor, waste compactor, trash compactor,
    baler, cardboard baler, roller, vibratory roller, floor polisher, polisher, floor scrubber, scrubber,
    scrubber dryer, sweeper, road sweeper, concrete pump, motor, engine, turbine, fan, industrial fan,
    injection moulding machine, extruder, robot cell, packaging machine, palletiser, palletizer, wrapper,
    stretch wrapper, pallet wrapper, centrifuge, dough mixer, meat slicer, slicer, mower, lawn mower,
    power float, winch, capstan, pipe threader, grinding machine, cnc router, laser cutter, waterjet,
    water jet cutter, spray booth, shot blaster, sandblaster, pressure washer, jet washer]
  vehicle: [forklift, fork lift, forklift truck, fork lift truck, lift truck, reach truck, counterbalance truck,
    telehandler, telescopic handler, order picker, stock picker, tugger, tug, tow tractor, tow truck,
    electric pallet truck, powered pallet truck, pallet stacker, stacker truck, electric stacker,
    truck, lorry, hgv, van, car, vehicle, vehicles, bus, tractor, excavator, mini excavator, digger, backhoe,
    bulldozer, dozer, loader, wheel loader, skid steer, skid steer loader, bobcat, dumper, dump truck,
    site dumper, crane, tower crane, mobile crane, crawler crane, overhead crane, gantry crane, jib crane,
    bridge crane, hoist, chain hoist, electric hoist, hoists, scissor lift, boom lift, cherry picker,
    aerial work platform, mobile elevating work platform, access platform, lift, elevator, escalator,
    moving walkway, travelator, goods lift, passenger lift, platform lift, dock leveller, dock leveler,
    golf cart, buggy, e scooter, electric scooter, scooter, mobility scooter, motorcycle, motorbike,
    quad bike, ride on mower, sweeper truck, road roller, grader, trencher, piling rig, drilling rig,
    concrete truck, mixer truck, fire engine, ambulance, tram, train, locomotive]
  robot: [robot, robots, robotic, other robot, agv, amr, automated guided vehicle, autonomous mobile robot,
    mobile robot, delivery robot, cleaning robot, drone, cobot, collaborative robot, industrial robot,
    manipulator, robot arm, robotic arm, automated forklift, shuttle robot, robotic vacuum]
  person: [person, persons, people, human, humans, worker, workers, man, men, woman, women, pedestrian,
    pedestrians, crowd, visitor, visitors, operator, child, children, staff, patient, patients, occupant,
    occupants, mannequin, figure, entourage, standing man, sitting woman]
  hot_equipment: [heater, space heater, radiator, boiler, furnace, stove, oven, combi oven, pizza oven, cooker,
    range cooker, hob, induction hob, fireplace, fire place, burner, bunsen burner, hot water tank,
    hot water cylinder, water heater, calorifier, heat pump, deep fat fryer, fryer, deep fryer, griddle,
    grill, chargrill, salamander, hot plate, hotplate, bain marie, steam kettle, tilting kettle, kettle,
    urn, water boiler, autoclave, steriliser, sterilizer, kiln, forge, smelter, crucible, melting pot,
    heat press, tar boiler, bitumen boiler, hot work, steam generator, sauna, sauna heater, infrared heater,
    patio heater, fan heater, hot air gun, heat gun, soldering iron, glue gun, hot plate stirrer,
    incinerator, fire pit, barbecue, bbq, flare, chimney, flue]
  electrical: [electrical panel, electric panel, distribution board, distribution panel, switchboard,
    switchgear, transformer, substation, high voltage, live cable, power cable, electrical cabinet,
    electrical enclosure, breaker panel, panelboard, fuse box, consumer unit, battery, batteries,
    battery rack, battery bank, battery charger, charger, charging station, charging point, ev charger,
    uninterruptible power supply, ups, motor control centre, motor control center, mcc, power distribution unit,
    pdu, inverter, rectifier, busbar, bus duct, control panel, electrical equipment, meter cabinet,
    isolator, disconnect switch, capacitor bank, generator set, solar inverter, electric meter, db]
  hazardous_material: [gas, gas cylinder, gas cylinders, gas bottle, gas bottles, gas cage, gas store,
    propane, butane, lpg, acetylene, oxygen cylinder, hydrogen, nitrogen cylinder, chemical, chemicals,
    chemical store, chemical storage, fuel, fuel tank, fuel store, diesel, diesel tank, petrol, gasoline,
    solvent, solvents, acid, alkali, paint store, flammable, flammables, flammable cabinet, coshh cabinet,
    coshh, explosive, explosives, hazardous, hazmat, hazardous waste, oil drum, drum store, ibc, ibc tank,
    liquid nitrogen, cryogenic, dewar, biohazard, clinical waste, sharps bin, radioactive, fume cupboard,
    fume hood, cylinder cage, cylinder store, asbestos]
  fall_hazard: [floor hole, hole in floor, floor opening, open edge, leading edge, shaft, lift shaft, pit,
    inspection pit, service pit, trench, excavation, manhole, open manhole, hole, void, loading dock edge,
    dock edge, stair opening, roof light, unprotected edge, sump, riser opening]
  temporary_works: [scaffold, scaffolding, scaffold tower, mobile tower, tower scaffold, ladder, ladders,
    step ladder, stepladder, extension ladder, trestle, trestles, formwork, shoring, falsework, prop, props,
    acrow prop, back prop, podium, podium step, podium steps, hop up, stillage, temporary works, trench box, edge protection]
  barrier: [barrier, temporary barrier, barricade, safety fence, temporary fence, heras fence, fence,
    hoarding, cone, cones, traffic cone, pylon, warning tape, exclusion zone, construction site,
    work zone, danger zone, crowd barrier, water filled barrier, chapter 8 barrier, jersey barrier]

  stair: [stair, stairs, staircase, stairway, stairwell, ramp, steps, step, spiral stair, flight, stair flight,
    winder, landing]
  trolley: [trolley, trolleys, cart, carts, hand truck, sack truck, sack barrow, wheelbarrow, barrow, dolly,
    hand pallet truck, manual pallet truck, pallet jack, pallet truck, roll cage, cage trolley,
    platform truck, laundry trolley, linen trolley, crash cart, crash trolley, medication trolley,
    drug trolley, meal trolley, tea trolley, housekeeping trolley, utility cart, shopping trolley,
    hospital bed, patient trolley, stretcher, gurney, wheelchair, hoist sling, commode]
  seating: [chair, chairs, stool, stools, armchair, seat, seats, seating, sofa, couch, bench, benches,
    recliner, ottoman, pouf, beanbag, bean bag, office chair, task chair, lounge chair, stacking chair,
    bar stool, pew, settee]
  fire_equipment: [fire extinguisher, extinguisher, fire hose, hose reel, fire hose reel, hydrant, fire alarm,
    call point, fire blanket, fire point, sprinkler, fire bucket, dry riser, wet riser, fire panel]
  table: [table, tables, desk, desks, hot desk, sit stand desk, standing desk, workbench, work bench,
    work table, worktable, counter, countertop, counter top, reception desk, reception counter,
    workstation, work station, lab bench, laboratory bench, bench top, worktop, island, kitchen island,
    serving counter, bar counter, conference table, meeting table, dining table, coffee table, side table,
    trestle table, examination couch, treatment couch, operating table, lectern, podium desk, checkout]
  appliance: [appliance, fridge, refrigerator, freezer, chest freezer, dishwasher, washing machine, dryer,
    tumble dryer, microwave, printer, copier, photocopier, plotter, vending machine, coffee machine,
    television, tv, display screen, ice machine, water cooler, water dispenser, server rack, server,
    server cabinet, data cabinet, comms cabinet, network cabinet, x ray, x ray machine, mri, ct scanner,
    scanner, ultrasound, ventilator, infusion pump, patient monitor, incubator, microscope, spectrometer,
    analyser, analyzer, fume extractor, biosafety cabinet, safety cabinet, laminar flow cabinet,
    dishwasher, glasswasher, glass washer, cash machine, atm, ticket machine, air handling unit, ahu, fan coil unit,
    dehumidifier, humidifier, pump, sump pump, booster pump, circulating pump, air purifier, projector, medical device]
  furniture: [furniture, furnishing, furnishings, piano, plant, plants, planter, pot plant, potted plant,
    pot, screen, partition screen, desk screen, room divider, coat stand, coat rack, hat stand, display stand,
    easel, flip chart, whiteboard, mobile whiteboard, lamp stand, rug, mat, bin, waste bin, litter bin,
    recycling bin, pedestal, mobile pedestal, crate, crates, box, boxes, pallet, pallets, tote, bin tote,
    kiosk, plinth display]
  storage: [cabinet, cabinets, cupboard, cupboards, shelf, shelves, shelving, bookcase, bookshelf, wardrobe,
    closet, drawer, drawers, dresser, locker, lockers, rack, racks, racking, pallet racking, storage,
    bed, beds, bunk, bunk bed, cot, crib, filing cabinet, file cabinet, credenza, sideboard, tall cabinet,
    base cabinet, wall cabinet, tool cabinet, tool chest, plan chest, mobile shelving, cage, storage cage,
    chest, trunk, safe]
  sanitary: [sink, basin, washbasin, wash basin, hand basin, toilet, wc, urinal, shower, bathtub, bath tub,
    bath, tub, vanity, vanity unit, faucet, tap, mixer tap, bidet, drinking fountain, eyewash, eye wash,
    eye wash station, emergency shower, safety shower, cleaners sink, slop sink, sluice, mop sink, trough,
    scrub sink, hand dryer, toilet roll holder, grab rail, grab bar, soap dispenser]
  fixed_access: [fixed ladder, cat ladder, ship ladder, ships ladder, access ladder, wall ladder, roof ladder,
    vertical ladder, caged ladder, rung ladder, step iron, step irons, ladder fixed, ladder wall mounted]
  services_terminal: [air terminal, diffuser, grille, grill vent, vent, ventilation, duct, ductwork, light,
    lamp, luminaire, downlight, light fitting, light fixture, emergency light, exit light, light curtain,
    outlet, socket, power socket, switch, light switch, sensor, detector, smoke detector, thermostat,
    pipe, pipes, pipework, cable tray, cable ladder, trunking, conduit, sprinkler head, valve, damper,
    speaker, loudspeaker, ceiling fan, extract fan, exhaust fan, roller blind, blind, camera, cctv, access control, card reader, intercom, data outlet, floor box,
    radiator valve, drain, gully, floor drain, cleanout, meter, clock, wifi access point, access point]
  railing: [rail, rails, railing, railings, handrail, hand rail, guardrail, guard rail, balustrade, crash rail,
    bumper rail, wall guard, corner guard, kick plate rail, pedestrian guard rail, bollard, bollards,
    rack protector, column guard, column protector, kerb, curb]
  door: [door, doors, doorway, door frame, gate, gates, doorset, door set, roller shutter, shutter, rolling door,
    sectional door, overhead door, revolving door, sliding door, fire door, hatch, access hatch, turnstile,
    speed gate, entrance, exit]
  column: [column, columns, pillar, pier, post, posts, stanchion, pilaster]
  wall: [wall, walls, partition, partitions, basic wall, curtain wall, stacked wall, retaining wall, wall panel,
    cladding, panel wall, parapet, glazed partition, glazed screen, screen panel, wall tile, wall tiles,
    wall lining, lining, skirting, skirting board, dado rail, stud wall, drywall, blockwork, brickwork, masonry]
  place: [zone, zones, area, areas, bay, bays, aisle, aisles, lane, lanes, route, walkway, corridor, room,
    space, region, parking, car park, parking bay, parking space, loading bay, plant room, yard, site,
    department, office, human resources, reception area, footprint, clearance, clearance zone,
    access zone, safe zone, assembly point, muster point]
  beam: [beam, beams, member, rafter, rafters, purlin, joist, joists, truss, girder, lintel, wide flange,
    mullion, transom, brace, bracing, strut, tie, cross bracing, universal beam, channel, angle, hollow section]
  marker: [sign, signs, signage, symbol, pictogram, label, marking, markings, marker, notice, placard, plaque,
    decal, sticker, poster, legend, annotation, tag, icon, placeholder, outline, floor marking, line marking,
    road marking, hatching, warning sign, safety sign, exit sign, wayfinding, wayfinding sign, map,
    evacuation plan, tactile paving]
  recessed: [recessed, semi recessed, flush mounted, concealed]
  office_item: [stapler, staplers, hole punch, phone, telephone, desk phone, monitor, screen monitor,
    keyboard, mouse, laptop, computer, pc, desktop computer, tablet, paper tray, letter tray, in tray,
    desk lamp, calculator, pen holder, book, books, binder, document tray, clipboard]
  slab: [slab, slabs, floor, floors, ceiling, ceilings, roof, roofs, foundation, footing, footings, plinth,
    covering, floor finish, screed, raised floor, suspended ceiling, ceiling tile, soffit, decking, deck,
    paving, pad, ground slab, topping, finish, floor tile, floor tiles, tile, tiles, carpet, carpet tile, vinyl]
  window: [window, windows, skylight, rooflight, glazing, glazed, pane, vision panel, louvre, louver,
    curtain panel, storefront]
  virtual: [sink hole, sink cut out, bolt hole, core hole, cable hole, opening, void opening, reference plane, grid, level, room separator, area boundary, mass]

# "electric pallet truck" vs "pallet truck": the longer phrase always wins.
abbreviations:          # word -> (category, expansion); 'upper' ones count only in capitals
  mewp: [vehicle, mobile elevating work platform]
  mewps: [vehicle, mobile elevating work platforms]
  hgv: [vehicle, heavy goods vehicle]
  lgv: [vehicle, large goods vehicle]
  flt: [vehicle, fork lift truck]
  agv: [robot, automated guided vehicle]
  agvs: [robot, automated guided vehicles]
  amr: [robot, autonomous mobile robot]
  amrs: [robot, autonomous mobile robots]
  cnc: [machinery, computer numerical control machine]
  lpg: [hazardous_material, liquefied petroleum gas]
  ibc: [hazardous_material, intermediate bulk container]
  mcc: [electrical, motor control centre]
  pdu: [electrical, power distribution unit]
  ups: [electrical, uninterruptible power supply]
  hv: [electrical, high voltage]
  lv: [electrical, low voltage]
  db: [electrical, distribution board]
  ahu: [appliance, air handling unit]
  fcu: [appliance, fan coil unit]
upper_only: [ups, db, lv, hv, flt, pc, tv, wc]

adjectives:             # word -> the least danger it gives its head (a modifier never lowers)
  hot: 0.6
  heated: 0.55
  live: 0.6
  energised: 0.6
  energized: 0.6
  rotating: 0.6
  spinning: 0.6
  moving: 0.55
  motorised: 0.6
  motorized: 0.6
  powered: 0.6
  automatic: 0.4
  automated: 0.5
  electric: 0.45
  electrical: 0.45
  ride on: 0.9
  walk behind: 0.8
  self propelled: 0.85
  pressurised: 0.6
  pressurized: 0.6
  toxic: 0.8
  corrosive: 0.8
  sharp: 0.6
  industrial: 0.5
  heavy duty: 0.45
  wall mounted: 0.0
  wall mount: 0.0
  wall hung: 0.0
  floor mounted: 0.0
  floor standing: 0.0
  free standing: 0.0
  freestanding: 0.0
  surface mounted: 0.0
  ceiling mounted: 0.0
  pole mounted: 0.0
  desk mounted: 0.0
  bench mounted: 0.0

with_words: [with, incl, including, plus, containing, holding, carrying, loaded, of, w]
breakers: [for, by, near, next, beside, behind, at, in, "on", under, over, above, below, from, to, into, onto,
  around, parked, stored, against, along, between, opposite, adjacent, outside, inside, without, except,
  via, beyond, facing, serving, used, supplied, located, mounted, type]
neg_after: [free]
neg_before: ["no", non, not, anti]
conj: [and, or]
generic: [unit, units, equipment, device, devices, model, generic, generic model, object, element, item, items,
  component, components, family, assembly, system, systems, apparatus, kit, module, product, proxy, entity,
  station, fixture, fitting, accessory, mechanical equipment, specialty equipment, specialist equipment,
  special equipment, furniture system, casework, thing, stuff, block, group, nested, detail, instance, default,
  new, existing, custom, standard, misc, miscellaneous, other, stand, base, frame, body, support, holder,
  mount, bracket, cover, housing, enclosure, structure, tool, tools, machine unit]
# common words in names that are never "corrected" into a lexicon word
known: [cable, single, double, triple, flush, round, square, rectangular, fixed, light, heavy, duty, steel,
  timber, wood, wooden, concrete, glass, metal, plastic, white, black, grey, gray, large, small, medium, tall,
  short, wide, narrow, high, low, left, right, front, rear, back, side, top, bottom, upper, lower, inner, outer,
  interior, exterior, internal, external, level, storey, ground, first, second, third, north, south, east,
  west, standard, basic, simple, panel, panels, plate, plates, sheet, board, boards, frame, frames, glazed,
  solid, hollow, open, closed, folding, sliding, swing, pivot, hinged, rated, fire, smoke, acoustic,
  thermal, insulated, curved, straight, corner, angled, vertical, horizontal, mobile, portable, permanent,
  temporary, modular, compact, mini, micro, double, twin, metric, imperial, inch, style, series, version,
  copy, new, old, demolished, existing, proposed, scale, scales, weighing, balance, stand, standing, height,
  width, depth, length, radius, diameter, thickness, finish, colour, color, brand, model, make, unit, floor,
  floors, water, cold, warm, dry, wet, clean, dirty, safe, safety, security, emergency, staff, public, private,
  office, kitchen, bathroom, bedroom, lobby, hall, store, shop, retail, dining, lounge, meeting, training,
  study, library, ward, theatre, theater, clinic, laboratory, lab, warehouse, factory, workshop, garage,
  plant, pallet, pallets, post, posts, rail, rails, track, tracks, line, lines, point, points, cable, cables,
  human, resources, hot, free, zone, parking, recessed, sign, lift, lifts, press, mill, tug, tie, angle,
  channel, pad, deck, finish, flight, landing, island, mass, grid, level, figure, entrance, exit, pot, mat,
  box, bin, chest, trunk, safe, cage, tag, map, book, mouse, tablet, screen, stand, tap, bath, tub, trough,
  bench, table, chair, seat, sofa, bed, desk, door, gate, wall, column, beam, slab, roof, stair, step, ramp,
  window, pane, sink, toilet, shower, vent, duct, pipe, lamp, outlet, socket, switch, sensor, meter, clock,
  valve, drain, camera, speaker, hole, pit, shaft, void, prop, cone, fence, crane, hoist, truck, lorry, van,
  car, bus, tram, train, robot, drone, person, man, woman, worker, people, heater, oven, stove, boiler,
  grill, urn, kiln, forge, fryer, kettle, gas, fuel, acid, drill, saw, grinder, router, planer, sander,
  mixer, pump, motor, engine, fan, roller, sweeper, scrubber, polisher, baler, winch, lathe, welder]
