# Spanish lexicon. Head rule: the FIRST noun of the first noun phrase ("carretilla elevadora" is a
# carretilla that lifts); the phrase ends at de/del/para/con/... Accents are dropped (ó -> o).
lang: es
head: first

terms:
  welding: [soldadora, equipo de soldadura, soldador, soplete, cortadora de plasma, grupo de soldadura]
  power_tool: [amoladora, amoladora radial, esmeriladora, sierra, sierra circular, motosierra, sierra de cinta,
    taladro, taladradora, martillo percutor, martillo neumatico, martillo demoledor, clavadora, lijadora,
    fresadora de mano, rozadora, herramienta electrica, cortadora, tronzadora, hincadora]
  machinery: [maquina, maquinas, hormigonera, mezcladora, amasadora, compresor, generador, grupo electrogeno,
    cinta transportadora, transportador, trituradora, compactadora, bandeja vibratoria, prensa, plegadora,
    torno, fresadora, centro de mecanizado, cizalla, guillotina, fregadora, barredora, bomba, motor, turbina,
    empacadora, compactador de residuos, hidrolimpiadora]
  vehicle: [carretilla elevadora, carretillas elevadoras, carretilla, montacargas, apiladora, recogepedidos,
    tractor, camion, vehiculo, coche, furgoneta, excavadora, retroexcavadora, miniexcavadora, pala cargadora,
    bulldozer, dumper, grua, grua torre, puente grua, polipasto, plataforma elevadora, elevador, ascensor,
    escalera mecanica, pasillo rodante, manipulador telescopico, patinete electrico, patinete,
    transpaleta electrica]
  robot: [robot, robots, robot movil, vehiculo de guiado automatico, dron, brazo robotico]
  person: [persona, personas, hombre, mujer, trabajador, trabajadores, operario, operarios, peaton,
    peatones, visitante, paciente, nino]
  hot_equipment: [radiador, calefactor, calefaccion, caldera, horno, hornos, cocina, placa de coccion,
    freidora, autoclave, esterilizador, forja, fragua, quemador, mechero bunsen, calentador, termo,
    bomba de calor, parrilla, plancha, chimenea, estufa, sauna]
  electrical: [cuadro electrico, armario electrico, tablero electrico, transformador, subestacion,
    alta tension, bateria, baterias, cargador, punto de recarga, estacion de carga, sai, inversor]
  hazardous_material: [gas, bombona, bombona de gas, botella de gas, productos quimicos, producto quimico,
    quimicos, combustible, gasoleo, gasolina, disolvente, acido, inflamable, inflamables, explosivo,
    explosivos, armario de seguridad, vitrina de gases, campana extractora de gases, materiales peligrosos]
  fall_hazard: [hueco, hueco de forjado, zanja, excavacion, foso, pozo, arqueta, borde de forjado, agujero]
  temporary_works: [andamio, andamios, escalera de mano, escalera portatil, escalera de tijera, puntal,
    puntales, encofrado, caballete, caballetes, torre de andamio]
  barrier: [barrera, barreras, valla, vallas, vallado, valla de obra, cono, conos, baliza, cinta de
    balizamiento, obra, zona de obras, zona peligrosa]
  stair: [escalera, escaleras, rampa, peldano, peldanos, escalon, escalones, descansillo, grada]
  trolley: [transpaleta, transpaleta manual, carro, carros, carrito, carretilla de mano, carretilla manual,
    cama hospitalaria, camilla, silla de ruedas, carro de curas, carro de limpieza]
  seating: [silla, sillas, sillon, sillones, taburete, taburetes, asiento, asientos, sofa, banco, banqueta,
    butaca, butacas]
  fire_equipment: [extintor, extintores, boca de incendio, bie, hidrante, pulsador de alarma, manta ignifuga]
  table: [mesa, mesas, escritorio, escritorios, banco de trabajo, mostrador, encimera, mesa de laboratorio,
    puesto de trabajo, recepcion]
  appliance: [frigorifico, nevera, congelador, lavavajillas, lavadora, secadora, microondas, impresora,
    fotocopiadora, maquina expendedora, cafetera, television, pantalla, rack de servidores, microscopio,
    aparato, equipo medico]
  furniture: [mueble, muebles, mobiliario, piano, planta, plantas, jardinera, maceta, biombo, perchero,
    papelera, contenedor, palet, palets, caja, cajas]
  storage: [armario, armarios, estanteria, estanterias, estante, balda, librero, taquilla, taquillas,
    cajonera, cajon, comoda, cama, camas, rack, litera]
  sanitary: [lavabo, fregadero, inodoro, retrete, urinario, ducha, banera, grifo, bide, lavamanos,
    ducha de emergencia, lavaojos]
  fixed_access: [escalera fija, escala fija, escalera de gato, escalera vertical, escalera con jaula, pates]
  services_terminal: [rejilla, difusor, ventilacion, conducto, luminaria, lampara, iluminacion, enchufe,
    toma de corriente, interruptor, sensor, detector, termostato, tuberia, bandeja de cables, valvula,
    camara, altavoz, sumidero]
  railing: [barandilla, barandal, pasamanos, antepecho, quitamiedos, bolardo, bordillo, guardarrail]
  door: [puerta, puertas, porton, cancela, puerta cortafuegos, marco, persiana, trampilla, torno de acceso]
  column: [columna, columnas, pilar, pilares, poste]
  wall: [muro, muros, pared, paredes, tabique, tabiques, muro cortina, fachada, mamposteria]
  place: [zona, zonas, area, pasillo, pasillos, sala, local, aparcamiento, estacionamiento, plaza de
    aparcamiento, muelle, espacio, nave, oficina]
  beam: [viga, vigas, vigueta, correa, dintel, cercha, travesano, montante]
  marker: [senal, senales, senalizacion, cartel, carteles, pictograma, simbolo, marca, marcado, etiqueta,
    rotulo, placa]
  recessed: [empotrado, empotrada, semiempotrado, embutido]
  office_item: [grapadora, perforadora, telefono, teclado, raton, ordenador, portatil]
  slab: [losa, losas, forjado, suelo, piso, techo, falso techo, cubierta, tejado, cimentacion, zapata,
    solera, pavimento]
  window: [ventana, ventanas, acristalamiento, claraboya, lucernario, vidrio, cristal]
  virtual: [abertura, hueco de paso]
abbreviations:
  sai: [electrical, sistema de alimentacion ininterrumpida]
  bie: [fire_equipment, boca de incendio equipada]
upper_only: [sai, bie]
adjectives:
  caliente: 0.6
  electrico: 0.45
  electrica: 0.45
  movil: 0.45
  automatico: 0.4
  motorizado: 0.6
with_words: [con, conteniendo, incl]
breakers: [de, del, para, por, junto, cerca, sobre, bajo, en, sin, entre, tipo, prohibido, prohibida,
  aparcado, aparcada, estacionado]
neg_after: []
neg_before: ["no", sin]
conj: [y, o, e]
generic: [unidad, equipo, elemento, objeto, componente, sistema, modelo, conjunto, soporte, dispositivo,
  generico]
known: [hormigon, madera, acero, vidrio, metal, simple, doble, interior, exterior, derecha, izquierda,
  estandar, nivel, planta, elevadora, elevadoras, manual, cortafuegos]
