
async function loadBakedCubes() {}
