# Italian lexicon. Head rule: the FIRST noun of the first noun phrase ("carrello elevatore" is a
# carrello that lifts); the phrase ends at di/da/per/con/... Accents are dropped.
lang: it
head: first

terms:
  welding: [saldatrice, saldatrici, saldatore, cannello, saldatura, taglio plasma]
  power_tool: [smerigliatrice, flessibile, mola, sega, sega circolare, motosega, sega a nastro, troncatrice,
    trapano, trapani, tassellatore, martello demolitore, martello pneumatico, chiodatrice, levigatrice,
    fresatrice manuale, scanalatrice, utensile elettrico, carotatrice, battipalo]
  machinery: [macchina, macchine, macchinario, macchinari, betoniera, betoniere, impastatrice, compressore,
    generatore, gruppo elettrogeno, nastro trasportatore, trasportatore, frantoio, compattatore, piastra
    vibrante, pressa, presse, piegatrice, tornio, fresatrice, centro di lavoro, cesoia, taglierina,
    lavasciuga, spazzatrice, pompa, motore, turbina, pressa per balle, idropulitrice]
  vehicle: [carrello commissionatore, commissionatore, carrello elevatore, carrelli elevatori, muletto, muletti, sollevatore telescopico, commissionatore,
    trattore, camion, autocarro, veicolo, veicoli, auto, automobile, furgone, escavatore, miniescavatore,
    pala gommata, ruspa, bulldozer, dumper, gru, gru a torre, carroponte, paranco, piattaforma aerea,
    piattaforma elevabile, ascensore, montacarichi, scala mobile, tappeto mobile, monopattino elettrico,
    monopattino, transpallet elettrico]
  robot: [robot, robot mobile, veicolo a guida automatica, drone, braccio robotico]
  person: [persona, persone, uomo, donna, operaio, operai, lavoratore, lavoratori, pedone, pedoni,
    visitatore, paziente, bambino]
  hot_equipment: [radiatore, termosifone, stufa, caldaia, forno, forni, forno a legna, cucina, piano cottura,
    friggitrice, autoclave, sterilizzatrice, forgia, fucina, bruciatore, becco bunsen, scaldabagno,
    boiler, pompa di calore, griglia, piastra, camino, sauna]
  electrical: [quadro elettrico, armadio elettrico, cabina elettrica, trasformatore, alta tensione, batteria,
    batterie, caricabatterie, colonnina di ricarica, stazione di ricarica, inverter, gruppo di continuita]
  hazardous_material: [gas, bombola, bombole, bombola di gas, prodotti chimici, prodotto chimico, sostanze
    chimiche, carburante, gasolio, benzina, solvente, acido, infiammabile, infiammabili, esplosivo,
    armadio di sicurezza, cappa chimica, cappa aspirante, materiali pericolosi]
  fall_hazard: [foro, foro nel solaio, apertura nel solaio, scavo, trincea, fossa, pozzo, pozzetto, botola
    aperta, bordo solaio]
  temporary_works: [ponteggio, ponteggi, trabattello, scala portatile, scala a pioli, scaleo, puntello,
    puntelli, cassaforma, casseforme, cavalletto, cavalletti]
  barrier: [barriera, barriere, recinzione, recinzione di cantiere, transenna, transenne, cono, coni,
    nastro segnaletico, cantiere, zona di cantiere, zona pericolosa]
  stair: [scala, scale, rampa, gradino, gradini, pianerottolo, gradinata]
  trolley: [transpallet, transpallet manuale, carrello, carrelli, carriola, letto ospedaliero, barella,
    sedia a rotelle, carrello medicazione, carrello pulizie]
  seating: [sedia, sedie, poltrona, poltrone, sgabello, sgabelli, seduta, sedute, divano, panca, panchina]
  fire_equipment: [estintore, estintori, idrante, naspo, manichetta, pulsante antincendio, coperta antifiamma]
  table: [tavolo, tavoli, tavola, scrivania, scrivanie, banco da lavoro, bancone, piano di lavoro,
    banco laboratorio, postazione di lavoro, reception]
  appliance: [frigorifero, frigo, congelatore, lavastoviglie, lavatrice, asciugatrice, microonde, stampante,
    fotocopiatrice, distributore automatico, macchina del caffe, televisore, schermo, armadio rack,
    microscopio, apparecchio, apparecchiatura medica]
  furniture: [mobile, mobili, arredo, arredi, pianoforte, pianta, piante, fioriera, vaso, paravento,
    appendiabiti, cestino, pallet, bancale, cassa]
  storage: [armadio, armadi, scaffale, scaffali, scaffalatura, mensola, libreria, armadietto, armadietti,
    cassettiera, cassetto, comò, letto, letti, rack, cassettone]
  sanitary: [lavabo, lavello, lavandino, wc, water, vaso sanitario, orinatoio, doccia, vasca, vasca da bagno,
    rubinetto, bidet, doccia di emergenza, lavaocchi]
  fixed_access: [scala fissa, scala alla marinara, scala a gabbia, scala verticale]
  services_terminal: [griglia di ventilazione, diffusore, bocchetta, ventilazione, condotto, canale, lampada,
    apparecchio illuminante, plafoniera, presa, presa elettrica, interruttore, sensore, rilevatore,
    termostato, tubo, tubazione, passerella portacavi, valvola, telecamera, altoparlante]
  railing: [parapetto, ringhiera, corrimano, balaustra, guardrail, dissuasore, paracolpi, cordolo]
  door: [porta, porte, portone, cancello, porta tagliafuoco, telaio, serranda, botola, tornello]
  column: [pilastro, pilastri, colonna, colonne, montante]
  wall: [muro, muri, parete, pareti, tramezzo, tramezzi, facciata continua, facciata, muratura]
  place: [zona, zone, area, corsia, corridoio, sala, locale, parcheggio, posto auto, banchina, spazio,
    capannone, ufficio]
  beam: [trave, travi, travetto, arcareccio, architrave, capriata, traverso]
  marker: [cartello, cartelli, segnale, segnaletica, pittogramma, simbolo, marcatura, etichetta, targa,
    adesivo]
  recessed: [incassato, incassata, a incasso, semi incasso]
  office_item: [pinzatrice, cucitrice, perforatore, telefono, tastiera, computer, portatile]
  slab: [solaio, solai, soletta, pavimento, soffitto, controsoffitto, copertura, tetto, fondazione, plinto,
    massetto]
  window: [finestra, finestre, vetrata, lucernario, vetro, serramento]
  virtual: [apertura, vano]
abbreviations:
  ups: [electrical, gruppo di continuita]
adjectives:
  caldo: 0.6
  calda: 0.6
  elettrico: 0.45
  elettrica: 0.45
  automatico: 0.4
  motorizzato: 0.6
with_words: [con, contenente, incl]
breakers: [di, del, della, dei, degli, delle, da, per, presso, vicino, su, sopra, sotto, in, nel, nella,
  senza, tra, fra, tipo, vietato, vietata, parcheggiato, parcheggiata]
neg_after: []
neg_before: [non, senza]
conj: [e, o, ed]
generic: [unita, attrezzatura, elemento, oggetto, componente, sistema, modello, insieme, supporto,
  dispositivo, generico]
known: [calcestruzzo, legno, acciaio, vetro, metallo, semplice, doppio, interno, esterno, destra, sinistra,
  standard, livello, piano, elevatore, elevatori, manuale, tagliafuoco]
