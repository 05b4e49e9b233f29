// SPDX-License-Identifier: GPL-2.0-only
// placeholder, replaced below
int main() { return 0; }
