// kpa_ram_ecp5: kpa_ram with OutReg = 1 on ECP5 DP16KD block RAMs, whose output register
// (REGMODE_B OUTREG) is the second read stage. kpa_ram instantiates it when KPA_ECP5_EBR is
// defined (scripts/fpga-report's ECP5 synthesis); Yosys's own ECP5 block-RAM mapping leaves
// that register unused (NOREG), and a fabric register after the RAM then waits for the block's
// slower clock-to-output plus a route.
//
// Same behaviour as kpa_ram with OutReg = 1: read latency 2, rdata_o holds between reads; a read
// and a write of the same address in one cycle are not allowed (kpa_ram asserts it in
// simulation). Port A writes, port B reads. Each block is Depth words deep at the widest DP16KD
// data width that holds them (x18 up to 1024 words, x9 2048, x4 4096, x2 8192, x1 16384), and
// ceil(Width / that) blocks side by side hold the word. testbench/rtl/kpa_ram_ecp5_test.cc
// checks it against kpa_ram on a model of the DP16KD (testbench/rtl/dp16kd_model.sv).
module kpa_ram_ecp5 #(
  parameter int unsigned Width = 8,
  parameter int unsigned Depth = 1024,
  localparam int unsigned AddrWidth = (Depth > 1) ? $clog2(Depth) : 1
) (
  input  logic                 clk_i,
  input  logic                 we_i,
  input  logic [AddrWidth-1:0] waddr_i,
  input  logic [Width-1:0]     wdata_i,
  input  logic                 re_i,
  input  logic [AddrWidth-1:0] raddr_i,
  output logic [Width-1:0]     rdata_o
);

  // Data width of one block, and the address pins below the word address: in x18 mode
  // AD[1:0] are the byte enables of a write and AD[3:2] unused; narrower modes use fewer.
  localparam int unsigned BlockWidth = (Depth <= 1024) ? 18 : (Depth <= 2048) ? 9 :
                                       (Depth <= 4096) ? 4 : (Depth <= 8192) ? 2 : 1;
  localparam int unsigned LowBits = (BlockWidth == 18) ? 4 : (BlockWidth == 9) ? 3 :
                                    (BlockWidth == 4) ? 2 : (BlockWidth == 2) ? 1 : 0;
  localparam int unsigned Blocks = (Width + BlockWidth - 1) / BlockWidth;

  if (Depth > 16384) begin : g_too_deep
    $error("kpa_ram_ecp5: Depth %0d is deeper than one DP16KD (16384 words)", Depth);
  end

  logic [13:0] wad, rad;  // the blocks' address pins
  assign wad = (14'(waddr_i) << LowBits) | ((BlockWidth == 18) ? 14'b11 : 14'b0);
  assign rad = 14'(raddr_i) << LowBits;

  logic [Blocks*BlockWidth-1:0] wdata, rdata;
  assign wdata   = (Blocks * BlockWidth)'(wdata_i);
  assign rdata_o = rdata[Width-1:0];
  if (Blocks * BlockWidth > Width) begin : g_pad
    logic unused_pad;  // the last block's columns above Width
    assign unused_pad = ^rdata[Blocks*BlockWidth-1:Width];
  end

  for (genvar b = 0; b < Blocks; b++) begin : g_block
    logic [17:0] dia;
    logic [17:0] dob;
    logic [17:0] unused_doa;  // port A only writes
    assign dia = 18'(wdata[b*BlockWidth +: BlockWidth]);
    assign rdata[b*BlockWidth +: BlockWidth] = dob[BlockWidth-1:0];
    if (BlockWidth < 18) begin : g_narrow
      logic unused_dob;  // data pins above the block's width
      assign unused_dob = ^dob[17:BlockWidth];
    end

    DP16KD #(
      .DATA_WIDTH_A(BlockWidth),
      .DATA_WIDTH_B(BlockWidth),
      .REGMODE_A("NOREG"),
      .REGMODE_B("OUTREG"),
      .RESETMODE("SYNC"),
      .ASYNC_RESET_RELEASE("SYNC"),
      .CSDECODE_A("0b000"),
      .CSDECODE_B("0b000"),
      .WRITEMODE_A("NORMAL"),
      .WRITEMODE_B("NORMAL"),
      .GSR("AUTO")
    ) u_dp16kd (
      .CLKA(clk_i), .CEA(1'b1), .OCEA(1'b1), .WEA(we_i), .RSTA(1'b0),
      .CSA0(1'b0), .CSA1(1'b0), .CSA2(1'b0),
      .ADA0(wad[0]), .ADA1(wad[1]), .ADA2(wad[2]), .ADA3(wad[3]), .ADA4(wad[4]),
      .ADA5(wad[5]), .ADA6(wad[6]), .ADA7(wad[7]), .ADA8(wad[8]), .ADA9(wad[9]),
      .ADA10(wad[10]), .ADA11(wad[11]), .ADA12(wad[12]), .ADA13(wad[13]),
      .DIA0(dia[0]), .DIA1(dia[1]), .DIA2(dia[2]), .DIA3(dia[3]), .DIA4(dia[4]),
      .DIA5(dia[5]), .DIA6(dia[6]), .DIA7(dia[7]), .DIA8(dia[8]), .DIA9(dia[9]),
      .DIA10(dia[10]), .DIA11(dia[11]), .DIA12(dia[12]), .DIA13(dia[13]), .DIA14(dia[14]),
      .DIA15(dia[15]), .DIA16(dia[16]), .DIA17(dia[17]),
      .DOA0(unused_doa[0]), .DOA1(unused_doa[1]), .DOA2(unused_doa[2]), .DOA3(unused_doa[3]),
      .DOA4(unused_doa[4]), .DOA5(unused_doa[5]), .DOA6(unused_doa[6]), .DOA7(unused_doa[7]),
      .DOA8(unused_doa[8]), .DOA9(unused_doa[9]), .DOA10(unused_doa[10]),
      .DOA11(unused_doa[11]), .DOA12(unused_doa[12]), .DOA13(unused_doa[13]),
      .DOA14(unused_doa[14]), .DOA15(unused_doa[15]), .DOA16(unused_doa[16]),
      .DOA17(unused_doa[17]),
      .CLKB(clk_i), .CEB(re_i), .OCEB(1'b1), .WEB(1'b0), .RSTB(1'b0),
      .CSB0(1'b0), .CSB1(1'b0), .CSB2(1'b0),
      .ADB0(rad[0]), .ADB1(rad[1]), .ADB2(rad[2]), .ADB3(rad[3]), .ADB4(rad[4]),
      .ADB5(rad[5]), .ADB6(rad[6]), .ADB7(rad[7]), .ADB8(rad[8]), .ADB9(rad[9]),
      .ADB10(rad[10]), .ADB11(rad[11]), .ADB12(rad[12]), .ADB13(rad[13]),
      .DIB0(1'b0), .DIB1(1'b0), .DIB2(1'b0), .DIB3(1'b0), .DIB4(1'b0), .DIB5(1'b0),
      .DIB6(1'b0), .DIB7(1'b0), .DIB8(1'b0), .DIB9(1'b0), .DIB10(1'b0), .DIB11(1'b0),
      .DIB12(1'b0), .DIB13(1'b0), .DIB14(1'b0), .DIB15(1'b0), .DIB16(1'b0), .DIB17(1'b0),
      .DOB0(dob[0]), .DOB1(dob[1]), .DOB2(dob[2]), .DOB3(dob[3]), .DOB4(dob[4]),
      .DOB5(dob[5]), .DOB6(dob[6]), .DOB7(dob[7]), .DOB8(dob[8]), .DOB9(dob[9]),
      .DOB10(dob[10]), .DOB11(dob[11]), .DOB12(dob[12]), .DOB13(dob[13]), .DOB14(dob[14]),
      .DOB15(dob[15]), .DOB16(dob[16]), .DOB17(dob[17])
    );
  end

endmodule
