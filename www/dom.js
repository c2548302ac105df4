// Small DOM builders shared by the views (tables of numbers, keyed legends).

/** A table row of plain data cells, one per text. */
export function dataRow(texts) {
  const row = document.createElement('tr');
  for (const text of texts) {
    const td = document.createElement('td');
    td.textContent = text;
    row.append(td);
  }
  return row;
}

/** A legend entry: a key swatch (class `key <className>`, colour in --key-colour) and its text. */
export function legendItem(className, text, colour) {
  const li = document.createElement('li');
  const key = document.createElement('span');
  key.className = `key ${className}`;
  if (colour) key.style.setProperty('--key-colour', colour);
  li.append(key, text);
  return li;
}
