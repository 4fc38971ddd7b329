# German lexicon. Head rule: the LAST noun, as in English; a compound's head is its last part
# ("Gabelstapler" is a Stapler = forklift, "Bürostuhl" a Stuhl). Words are folded (ä -> ae, ß -> ss).
# "*x" is a compound tail only (so English "stapler" stays the office item), "x*" a compound prefix
# ("schweiss*" catches Schweissgeraet); a plain word matches alone and as a tail.
lang: de
head: last

terms:
  welding: [plasmaschneider, schweissgeraet, schweissanlage, schweissbrenner, "schweiss*", "*schweissgeraet", schneidbrenner,
    loetstation, brenner schneidgeraet]
  power_tool: [schleifmaschine, "schleif*", "*schleifer", "*schleifmaschine", flex, trennschleifer,
    winkelschleifer, "*saege", "saege*", saege, kreissaege, kettensaege, bandsaege, stichsaege, bohrmaschine,
    bohrhammer, "*bohrer", bohrer, stemmhammer, presslufthammer, abbruchhammer, schlagbohrmaschine,
    elektrowerkzeug, werkzeug, nagler, druckluftnagler, mauernutfraese, "*fraese", fraese, hobel,
    hobelmaschine, tischfraese, pfahlramme, ramme, trennjaeger, kernbohrgeraet]
  machinery: [maschine, "maschine*", "*maschine", "*mischer", mischer, betonmischer, kompressor,
    stromaggregat, aggregat, foerderband, "*foerderer", foerderanlage, presse, "*presse", abkantpresse,
    motor, turbine, drehmaschine, fraesmaschine, cnc fraese, bearbeitungszentrum, ruettelplatte,
    verdichter, walze, muellpresse, ballenpresse, kehrmaschine, scheuersaugmaschine, poliermaschine,
    betonpumpe, brecher, zerkleinerer, haecksler, schere, tafelschere, spritzgussmaschine,
    hochdruckreiniger, stanze, "*stanze", walzwerk, wickler, palettierer, zentrifuge]
  vehicle: ["*stapler", gabelstapler, flurfoerderzeug, flurfoerderfahrzeug, hubwagen, elektrohubwagen,
    hochhubwagen, schubmaststapler, kommissionierer, schlepper, zugmaschine, lkw, pkw, fahrzeug,
    "*fahrzeug", auto, bagger, "*bagger", minibagger, radlader, lader, kran, "*kran", turmdrehkran,
    autokran, hallenkran, laufkran, hebebuehne, "*hebebuehne", hubarbeitsbuehne, scherenbuehne,
    arbeitsbuehne, teleskoplader, dumper, muldenkipper, kipper, aufzug, "*aufzug", fahrstuhl, lift,
    rolltreppe, fahrtreppe, laufband, hebezeug, flaschenzug, seilzug, traktor, gabelhubwagen, roller,
    elektroroller, tretroller]
  robot: [roboter, "*roboter", fahrerloses transportsystem, fahrerloses transportfahrzeug, fts, ftf,
    transportroboter, industrieroboter, knickarmroboter, drohne]
  person: [mensch, menschen, mann, frau, person, personen, arbeiter, mitarbeiter, fussgaenger, besucher,
    patient, kind, kinder]
  hot_equipment: [heizkoerper, "heiz*", heizung, heizgeraet, heizstrahler, kessel, "*kessel", heizkessel,
    ofen, "*ofen", backofen, brennofen, schmiede, esse, herd, "*herd", "herd*", kochfeld, kamin, brenner,
    waermepumpe, fritteuse, friteuse, autoklav, sterilisator, bunsenbrenner, grill, kippbratpfanne,
    warmwasserspeicher, boiler, durchlauferhitzer, sauna, schmelzofen, heissluftgeraet, loetkolben,
    heissluftpistole, "*radiator", radiator]
  electrical: [schaltschrank, verteiler, stromverteiler, unterverteilung, "*verteilung", hauptverteilung,
    "*verteiler", trafo, transformator, hochspannung, starkstrom, sicherungskasten, ladestation,
    "*ladestation", ladesaeule, elektroverteiler, elektroschrank, usv, batterie, batterien,
    batterieladegeraet, ladegeraet, akku, akkus, schaltanlage, niederspannungshauptverteilung,
    nshv, zaehlerschrank, umrichter, wechselrichter]
  hazardous_material: [gas, gasflasche, gasflaschen, "gas*flasche", "*gasflasche", gastank, gasleitung,
    chemikalie, chemikalien, gefahrstoff, gefahrstoffe, gefahrstoffschrank, kraftstoff, benzin, diesel,
    loesungsmittel, saeure, saeuren, lauge, brennbar, brennbare, explosiv, sprengstoff, heizoel, oeltank,
    tankstelle, flaschenlager, sicherheitsschrank, abzug, laborabzug, asbest]
  fall_hazard: [loch, deckenoeffnung, bodenoeffnung, absturzkante, graben, baugrube, grube, "*grube",
    schacht, "*schacht", aufzugsschacht, montagegrube, kanalschacht, oeffnung im boden]
  temporary_works: [geruest, "*geruest", baugeruest, rollgeruest, leiter, stehleiter, anlegeleiter,
    "*leiter", schalung, "*schalung", abstuetzung, stuetzbock, bock, deckenstuetze, spriesse]
  barrier: [absperrung, "*absperrung", absperrgitter, bauzaun, zaun, "*zaun", barriere, leitkegel, pylone,
    warnbake, baustelle, baustellenabsperrung, sperrzone, gefahrenbereich, schrankenanlage]

  stair: [treppe, "*treppe", treppen, "*treppen", rampe, "*rampe", stufe, stufen, treppenlauf, podest]
  trolley: [rollwagen, "*wagen", wagen, schubkarre, sackkarre, transportwagen, handhubwagen, rollbehaelter,
    rollcontainer, krankenbett, pflegebett, rollstuhl, trage, servierwagen, wäschewagen]
  seating: [stuhl, "*stuhl", stuehle, "*stuehle", hocker, "*hocker", sessel, "*sessel", sitzbank, "*sofa",
    sofa, couch, "*couch", sitz, "*sitz", "*bank", sitzgruppe]
  fire_equipment: [feuerloescher, loescher, "*loescher", hydrant, wandhydrant, brandschutz, brandmelder,
    druckknopfmelder, loeschdecke, feuerwehrschlauch]
  table: [tisch, tische, "*tisch", "*tische", schreibtisch, werkbank, werktisch, theke, "*theke", tresen,
    arbeitsplatte, empfangstheke, labortisch, stehtisch, besprechungstisch, behandlungsliege, op tisch]
  appliance: [kuehlschrank, "*kuehlschrank", gefrierschrank, "*spuelmaschine", geschirrspueler, waschmaschine,
    trockner, mikrowelle, drucker, kopierer, kaffeemaschine, kaffeevollautomat, fernseher, bildschirm,
    getraenkeautomat, automat, "*automat", serverschrank, netzwerkschrank, roentgengeraet, mikroskop,
    sicherheitswerkbank, lueftungsgeraet, pumpe, "*pumpe"]
  furniture: [moebel, "*moebel", einrichtung, klavier, pflanze, "*pflanze", blumenkuebel, kuebel,
    stellwand, garderobe, muelleimer, abfalleimer, papierkorb, palette, paletten, kiste, kisten]
  storage: [schrank, "*schrank", schraenke, "*schraenke", regal, "*regal", regale, kommode, spind, bett,
    "*bett", betten, hochregal, palettenregal, aktenschrank, rollcontainer buero, truhe, tresor, "*fach"]
  sanitary: [waschbecken, "*becken", becken, spuele, "*spuele", toilette, klosett, wc, urinal, dusche,
    "*dusche", badewanne, wanne, armatur, waschtisch, "*waschtisch", augendusche, notdusche, ausguss]
  fixed_access: [steigleiter, ortsfeste leiter, festleiter, dachleiter, steigeisen, schachtleiter]
  services_terminal: [zuluft, abluft, luftauslass, lueftung, "*lueftung", leuchte, "*leuchte", lampe,
    "*lampe", steckdose, "*steckdose", schalter, "*schalter", melder, rauchmelder, rohr, "*rohr", rohrleitung,
    kabeltrasse, kabelkanal, ventil, "*ventil", auslass, "*auslass", kamera, lautsprecher, abfluss, bodenablauf]
  railing: [gelaender, "*gelaender", handlauf, bruestung, leitplanke, rammschutz, anfahrschutz, poller,
    schutzgelaender]
  door: [tuer, "*tuer", tueren, "*tueren", tor, "*tor", garagentor, rolltor, schiebetor, zarge, tuerzarge,
    pforte, drehkreuz, rolladen, rollladen]
  column: [stuetze, "*stuetze", stuetzen, saeule, "*saeule", pfeiler, pfosten, "*pfosten"]
  wall: [wand, "*wand", waende, "*waende", mauer, "*mauer", trennwand, innenwand, aussenwand, mauerwerk,
    fassade, "*fassade"]
  place: [zone, "*zone", bereich, "*bereich", raum, "*raum", gang, "*gang", flaeche, "*flaeche", parkplatz,
    "*parkplatz", stellplatz, "*stellplatz", lager, halle, hof, buero, abteilung, verkehrsweg, fahrweg]
  beam: [traeger, "*traeger", sparren, pfette, unterzug, balken, "*balken", sturz, riegel, "*riegel"]
  marker: [schild, "*schild", schilder, hinweisschild, warnschild, verbotsschild, piktogramm, symbol,
    markierung, "*markierung", bodenmarkierung, beschriftung, aufkleber, plakat, kennzeichnung]
  recessed: [eingebaut, unterputz, eingelassen, einbau, versenkt]
  office_item: [hefter, tacker, locher, telefon, tastatur, maus, laptop, computer, monitor, rechner]
  slab: [decke, "*decke", boden, "*boden", bodenplatte, "*platte", platte, dach, "*dach", fundament,
    "*fundament", estrich, belag, "*belag", geschossdecke, bodenbelag]
  window: [fenster, "*fenster", verglasung, oberlicht, dachfenster, glasscheibe, scheibe]
  virtual: [oeffnung, aussparung, durchbruch, raumbegrenzung]

abbreviations:
  fts: [robot, fahrerloses Transportsystem]
  ftf: [robot, fahrerloses Transportfahrzeug]
  usv: [electrical, unterbrechungsfreie Stromversorgung]
  nshv: [electrical, Niederspannungshauptverteilung]
  uv: [electrical, Unterverteilung]
  lkw: [vehicle, Lastkraftwagen]
  pkw: [vehicle, Personenkraftwagen]
upper_only: [uv, fts, ftf]

adjectives:
  heiss: 0.6
  heisse: 0.6
  beheizt: 0.55
  elektrisch: 0.45
  elektrische: 0.45
  elektrischer: 0.45
  motorisiert: 0.6
  fahrbar: 0.5
  fahrbare: 0.5
  fahrerlos: 0.85
  fahrerlose: 0.85
  fahrerloses: 0.85

with_words: [mit, inkl, inklusive, samt]
breakers: [fuer, bei, neben, auf, im, in, unter, ueber, vor, hinter, von, vom, zum, zur, zu, ohne,
  zwischen, geparkt, abgestellt, gelagert]
neg_after: [frei, freie, freier, freies]
neg_before: [kein, keine, keinen, nicht]
conj: [und, oder]
generic: [einheit, anlage, element, bauteil, objekt, komponente, system, modell, typ, geraete, ausstattung,
  ausruestung, zubehoer, halterung, gestell, station, sonstiges, allgemein]
known: [statisch, praktisch, automatisch, elektrisch, hydraulisch, akustisch, kritisch, technisch,
  elektrotechnisch, haustechnisch, mechanisch, pneumatisch, optisch, ergonomisch, logistisch, statische,
  elektrische, elektrischer, elektrischen, technische, technischer, leichtbeton, beton, stahlbeton, holz,
  stahl, glas, metall, kunststoff, innen, aussen, links, rechts, oben, unten, gross, klein, hoch, niedrig,
  einfluegelig, zweifluegelig, horizontal, vertikal, panele, zwei, drei, eins, standard, brandschutz,
  erdgeschoss, obergeschoss, untergeschoss, dachgeschoss, geschoss, ebene, eingang,
  stapler, monitor, motor, rotor, tresor, sensor, reaktor, generator, kompressor, tor]
