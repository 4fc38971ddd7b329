# French lexicon. Head rule: the FIRST noun of the first noun phrase ("chariot élévateur" is a
# chariot that lifts, "panneau interdit aux chariots" a panneau = sign); the phrase ends at de/du/
# des/à/pour/avec/... Accents are dropped (é -> e).
lang: fr
head: first

terms:
  welding: [poste a souder, poste de soudure, soudeuse, soudure, chalumeau, decoupeur plasma]
  power_tool: [meuleuse, meuleuse d angle, disqueuse, tronconneuse, scie, scie circulaire, scie a ruban,
    scie sur table, perceuse, perforateur, marteau piqueur, brise beton, cloueuse, rainureuse, ponceuse,
    defonceuse, raboteuse, toupie, outil electrique, carotteuse, enfonce pieux]
  machinery: [machine, machines, betonniere, malaxeur, compresseur, groupe electrogene, generateur,
    convoyeur, tapis roulant, concasseur, compacteur, plaque vibrante, presse, presse plieuse, tour,
    fraiseuse, centre d usinage, cisaille, massicot, autolaveuse, monobrosse, balayeuse, pompe, moteur,
    turbine, broyeur, presse a balles, compacteur a dechets, injecteuse, machine outil, nettoyeur haute pression]
  vehicle: [chariot elevateur, chariot elevateurs, chariots elevateurs, chariot, chariots, transpalette electrique,
    gerbeur, preparateur de commandes, tracteur, camion, poids lourd, vehicule, voiture, fourgon,
    pelleteuse, pelle mecanique, mini pelle, bulldozer, chargeuse, tombereau, dumper, grue, grue a tour,
    pont roulant, palan, nacelle, nacelle elevatrice, plateforme elevatrice, ascenseur, monte charge,
    escalier mecanique, escalator, trottoir roulant, chariot telescopique, trottinette electrique, trottinette]
  robot: [robot, robots, robot mobile, vehicule a guidage automatique, drone, bras robotise]
  person: [personne, personnes, homme, femme, ouvrier, ouvriers, pieton, pietons, visiteur, patient, enfant]
  hot_equipment: [radiateur, chauffage, chaudiere, four, fours, four a pizza, cuisiniere, plaque de cuisson,
    friteuse, autoclave, sterilisateur, forge, fourneau, bruleur, bec bunsen, chauffe eau, ballon d eau chaude,
    pompe a chaleur, grill, cheminee, poele, etuve, sauna]
  electrical: [armoire electrique, tableau electrique, coffret electrique, transformateur, poste de
    transformation, haute tension, batterie, batteries, chargeur, borne de recharge, onduleur, tgbt,
    tableau divisionnaire]
  hazardous_material: [gaz, bouteille de gaz, bouteilles de gaz, produit chimique, produits chimiques,
    carburant, gasoil, essence, solvant, acide, inflammable, inflammables, explosif, armoire de securite,
    hotte chimique, sorbonne, matieres dangereuses]
  fall_hazard: [tremie, tranchee, fouille, fosse, puits, tampon, regard, tremie ouverte, tremie d ascenseur,
    bord de dalle, tremie de plancher]
  temporary_works: [echafaudage, echafaudages, echelle, escabeau, etai, etais, etaiement, coffrage,
    treteau, treteaux, echafaudage roulant]
  barrier: [barriere, barrieres, cloture, cloture de chantier, palissade, cone, cones, balise, rubalise,
    chantier, zone de chantier, zone dangereuse]
  stair: [escalier, escaliers, rampe, marche, marches, palier, gradin]
  trolley: [transpalette, transpalette manuel, diable, brouette, chariot de manutention, servante, lit medicalise,
    brancard, fauteuil roulant, chariot de soins, chariot de menage]
  seating: [chaise, chaises, fauteuil, fauteuils, tabouret, tabourets, siege, sieges, canape, banc, banquette]
  fire_equipment: [extincteur, extincteurs, robinet d incendie arme, ria, poteau incendie, borne incendie,
    declencheur manuel, couverture anti feu]
  table: [table, tables, bureau, bureaux, etabli, comptoir, plan de travail, paillasse, banque d accueil,
    table de reunion, poste de travail]
  appliance: [refrigerateur, frigo, congelateur, lave vaisselle, lave linge, seche linge, micro ondes,
    imprimante, photocopieur, distributeur, machine a cafe, televiseur, ecran, baie serveur, microscope,
    appareil, appareil medical, hotte]
  furniture: [meuble, meubles, mobilier, piano, plante, plantes, jardiniere, pot, cloison mobile, paravent,
    portemanteau, poubelle, corbeille, palette, palettes, caisse]
  storage: [armoire, armoires, placard, etagere, etageres, rayonnage, rayonnages, bibliotheque, casier,
    casiers, vestiaire, commode, tiroir, lit, lits, rack, racks, caisson]
  sanitary: [lavabo, evier, toilette, toilettes, wc, urinoir, douche, baignoire, robinet, bidet, vasque,
    lave mains, douche de securite, lave oeil]
  fixed_access: [echelle fixe, echelle a crinoline, echelle de toit, echelle a barreaux, crinoline]
  services_terminal: [bouche d aeration, grille, diffuseur, ventilation, gaine, luminaire, lampe, eclairage,
    prise, prise de courant, interrupteur, capteur, detecteur, thermostat, tuyau, canalisation, chemin de cable,
    vanne, camera, haut parleur]
  railing: [garde corps, rambarde, main courante, balustrade, glissiere, butee, potelet, bordure]
  door: [porte, portes, portail, portillon, porte coupe feu, bloc porte, huisserie, rideau metallique,
    volet roulant, trappe, tourniquet]
  column: [poteau, poteaux, colonne, colonnes, pilier, piliers]
  wall: [mur, murs, paroi, cloison, cloisons, mur rideau, voile, facade, maconnerie]
  place: [zone, zones, aire, allee, allees, couloir, salle, local, parking, stationnement, place de parking,
    quai, baie, espace, bureau paysager, atelier]
  beam: [poutre, poutres, solive, panne, chevron, linteau, traverse, montant, ferme]
  marker: [panneau, panneaux, signalisation, pictogramme, symbole, marquage, marquage au sol, etiquette,
    affiche, plaque, signaletique]
  recessed: [encastre, encastree, semi encastre, noye]
  office_item: [agrafeuse, perforatrice, telephone, clavier, souris, ordinateur, ordinateur portable]
  slab: [dalle, dalles, plancher, sol, plafond, faux plafond, toiture, toit, fondation, semelle, chape,
    revetement de sol, radier]
  window: [fenetre, fenetres, vitrage, verriere, lanterneau, vitre, baie vitree, chassis]
  virtual: [ouverture, reservation]
abbreviations:
  tgbt: [electrical, tableau general basse tension]
  ria: [fire_equipment, robinet d incendie arme]
upper_only: [ria]
adjectives:
  chaud: 0.6
  chaude: 0.6
  electrique: 0.45
  electriques: 0.45
  mobile: 0.45
  automatique: 0.4
  motorise: 0.6
  autoporte: 0.9
  autoportee: 0.9
with_words: [avec, contenant, incl]
breakers: [de, du, des, d, a, au, aux, pour, par, pres, sur, sous, dans, en, sans, contre, entre, type,
  interdit, interdite, stationne, range]
neg_after: []
neg_before: [pas, non, sans]
conj: [et, ou]
generic: [unite, equipement, element, objet, composant, systeme, modele, appareillage, ensemble, support,
  dispositif, materiel, generique]
known: [beton, bois, acier, verre, metal, simple, double, interieur, exterieur, droite, gauche, haut, bas,
  standard, niveau, etage, coupe, feu, vitree, porte, elevateur, elevatrice, manuel, manuelle]
