"""Writers: Nav2 map, danger mask and path (``nav2``), GeoJSON (``geojson``), whole floors and missions (``mission``)."""
