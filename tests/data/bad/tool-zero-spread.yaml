name: tool
spread_mm: 0
